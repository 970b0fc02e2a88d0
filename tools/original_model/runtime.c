/* A minimal run time for the original model's generated source (Simulink raccel target):
   the Simscape network through its compiled multibody functions, and a fixed-step RK4 loop
   with Simulink's major/minor step protocol. Sample times: 0 continuous, 1 fixed in minor
   step (major steps only), 2 and 3 the 1 ms and 10 ms measurement buffers. */
#include "mwstub.h"
#include "ramadan_2021.h"
extern X rtX; extern B rtB; extern DW rtDW; extern P rtP;
void MdlStart(void); void MdlInitialize(void); void MdlOutputs(int_T tid); void MdlUpdate(int_T tid);
void MdlDerivatives(void); void MdlEnable(void); void MdlOutputsTID4(int_T tid);
extern void rt_InitInfAndNaN(size_t);
extern real_T rtInf, rtMinusInf, rtNaN;

typedef struct { double *mValues; } RdvD; typedef struct { int *mValues; } RdvI; typedef struct { RdvD d; RdvI i; } Rdv;
static double rdv_d[8]; static int rdv_i[8]; static Rdv RDV = {{rdv_d}, {rdv_i}};
#define NET "ramadan_2021_5be9147a_1"
extern const char *ramadan_2021_5be9147a_1_compDerivs(const void *, const int *, const double *, const int *, const double *,
  const double *, const double *, const double *, double *, double *, void *);
extern const char *ramadan_2021_5be9147a_1_compOutputsKin(const void *, const double *, const int *, const double *,
  const double *, const double *, const double *, double *, void *);
extern const char *ramadan_2021_5be9147a_1_compOutputsDyn(const void *, const int *, const double *, const int *, const double *,
  const double *, const double *, const double *, double *, double *, int *, double *, void *);

/* three simulators of one network: 0 integrates its 29 states (outputs: the states), 1 and 2
   compute its outputs from states and inputs: group 0 the 117 kinematic ones, group 1 the 9
   dynamic ones (joint accelerations, a knee torque) */
static NeslSimulator sims[3] = {{0}, {1}, {2}};
static NeslSimulationDataData simdata[8]; static NeslSimulationData simd[8]; static int nsimd = 0;
static NeuDiagnosticManager diag;
NeslSimulator *nesl_lease_simulator(const char *name, int which, int group) { (void)name; return &sims[which == 0 ? 0 : 1 + group]; }
NeslSimulationData *nesl_create_simulation_data(void) {
  if (nsimd >= 8) { fprintf(stderr, "simscape: more simulation data than expected\n"); abort(); }
  simd[nsimd].mData = &simdata[nsimd]; return &simd[nsimd++]; }
int nesl_initialize_simulator(NeslSimulator *s, const NeModelParameters *p, NeuDiagnosticManager *m) { (void)s; (void)p; (void)m; return 0; }
NeuDiagnosticManager *rtw_create_diagnostics(void) { return &diag; }
void ramadan_2021_5be9147a_1_gateway(void) {}
static const int DYN_OUT[9] = {2, 5, 8, 11, 14, 17, 20, 23, 24};
static double out126[126];
double g_inputs[9];   /* the network's inputs at the last derivative call: joint torques, the push */
int ne_simulator_method(NeslSimulator *s, int method, NeslSimulationData *dd, NeuDiagnosticManager *m) {
  NeslSimulationDataData *d = dd->mData; (void)m;
  double u[9]; const double *in = d->mInputValues.mX; const int *off = d->mInputOffsets.mX;
  for (int k = 0; k < 9; k++) u[k] = in[off[k]];      /* each input comes with its derivatives */
  static double z[64]; static int modes[64]; static int en[64];
  for (int i = 0; i < 64; i++) en[i] = 1;
  if (s->which == 0) {
    const double *x = d->mContStates.mX;
    if (method == NESL_SIM_OUTPUTS) { memcpy(d->mOutputs.mX, x, 29 * sizeof(double)); return 0; }
    if (method == NESL_SIM_DERIVATIVES) {
      double err[4];
      memcpy(g_inputs, u, sizeof u);
      const char *r = ramadan_2021_5be9147a_1_compDerivs(&RDV, en, x, modes, u, z, z, z, d->mDx.mX, err, NULL);
      if (r) { fprintf(stderr, "simscape derivatives: %s\n", r); return 1; }
    }
    return 0;
  }
  if (method != NESL_SIM_OUTPUTS) return 0;
  if ((int)d->mOutputs.mN != (s->which == 2 ? 9 : 117)) { fprintf(stderr, "simscape outputs: %zu for simulator %d\n", d->mOutputs.mN, s->which); return 1; }
  const double *x = in + off[9];                      /* the 29 states follow the 9 inputs */
  double dv[29], er[4]; int derr[4];
  memset(out126, 0, sizeof out126);
  ramadan_2021_5be9147a_1_compOutputsKin(&RDV, x, modes, u, z, z, z, out126, NULL);
  ramadan_2021_5be9147a_1_compOutputsDyn(&RDV, en, x, modes, u, z, z, z, dv, out126, derr, er, NULL);
  if (s->which == 2) { for (int k = 0; k < 9; k++) d->mOutputs.mX[k] = out126[DYN_OUT[k]]; return 0; }
  int j = 0;
  for (int i = 0; i < 126; i++) { int dyn = 0; for (int k = 0; k < 9; k++) dyn |= DYN_OUT[k] == i; if (!dyn) d->mOutputs.mX[j++] = out126[i]; }
  return 0;
}
void dgemv(const char *trans, const ptrdiff_t *m, const ptrdiff_t *n, const double *alpha, const double *a, const ptrdiff_t *lda,
           const double *x, const ptrdiff_t *incx, const double *beta, double *y, const ptrdiff_t *incy) {
  ptrdiff_t M = *m, N = *n, L = *lda;
  if (*trans == 'N' || *trans == 'n') {
    for (ptrdiff_t i = 0; i < M; i++) { double s = 0; for (ptrdiff_t j = 0; j < N; j++) s += a[i + j*L] * x[j * *incx];
      y[i * *incy] = *alpha * s + (*beta == 0 ? 0 : *beta * y[i * *incy]); }
  } else {
    for (ptrdiff_t j = 0; j < N; j++) { double s = 0; for (ptrdiff_t i = 0; i < M; i++) s += a[i + j*L] * x[i * *incx];
      y[j * *incy] = *alpha * s + (*beta == 0 ? 0 : *beta * y[j * *incy]); }
  }
}

#define NX ((int)(sizeof(X) / sizeof(double)))
static double k1[NX], k2[NX], k3[NX], k4[NX], x0[NX], xt[NX];
static double t_now = 0;
static void set_time(double t, int major) {
  rtS->t = t; rtS->major = major;
  rtS->sample_hit[0] = 1; rtS->sample_hit[1] = major;
  rtS->sample_hit[2] = major && fabs(t - lround(t / 0.001) * 0.001) < 1e-9;
  rtS->sample_hit[3] = major && fabs(t - lround(t / 0.01) * 0.01) < 1e-9;
  rtS->sample_hit[4] = 0;
}
static void derivatives_at(double t, const double *x, double *k) {
  memcpy(&rtX, x, sizeof(X)); set_time(t, 0); rtS->dx = k; MdlOutputs(0); MdlDerivatives();
}
/* what the registration did: non-finite parameter values, zero-crossing states "uninitialized" */
static void init_registration_state(void) {
  rt_InitInfAndNaN(sizeof(real_T));
#include "init_statements.inc"
}
/* start: parameters as they are in rtP (set them before), the Simscape state from the caller */
extern PrevZCX rtPrevZCX;
int om_init(const double *simscape_state29) {
  nsimd = 0;                          /* MdlStart creates the simulation data anew */
  memset(&rtB, 0, sizeof(B)); memset(&rtDW, 0, sizeof(DW)); memset(&rtX, 0, sizeof(X)); memset(&rtPrevZCX, 0, sizeof(PrevZCX));
  init_registration_state();
  t_now = 0; rtS->tstart = 0; rtS->tfinal = 1e9; rtS->dx = k1; rtS->error = NULL; rtS->stop_requested = 0;
  set_time(0, 1);
  MdlStart(); MdlOutputsTID4(4); MdlInitialize(); MdlEnable();
  if (simscape_state29) memcpy(rtX.b5rfmaum11, simscape_state29, 29 * sizeof(double));
  return rtS->error ? 1 : 0;
}
/* one RK4 step of h; 0, 1 on an error, 2 when the model asks to stop (a joint out of range) */
int om_step(double h) {
  double t = t_now;
  set_time(t, 1); rtS->dx = k1; MdlOutputs(0); rtS->t_last_output = t; MdlUpdate(0);
  if (rtS->error) return 1;
  memcpy(x0, &rtX, sizeof(X));
  MdlDerivatives();
  for (int i = 0; i < NX; i++) xt[i] = x0[i] + 0.5 * h * k1[i];
  derivatives_at(t + 0.5 * h, xt, k2);
  for (int i = 0; i < NX; i++) xt[i] = x0[i] + 0.5 * h * k2[i];
  derivatives_at(t + 0.5 * h, xt, k3);
  for (int i = 0; i < NX; i++) xt[i] = x0[i] + h * k3[i];
  derivatives_at(t + h, xt, k4);
  for (int i = 0; i < NX; i++) xt[i] = x0[i] + h / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  memcpy(&rtX, xt, sizeof(X));
  t_now = t + h;
  if (rtS->error) return 1;
  return rtS->stop_requested ? 2 : 0;
}
/* for a variable-step solver (variable_step.py): a major step at time t in state x (outputs,
   then the discrete updates, as om_step does before it integrates), and the derivatives at
   (t, x) in a minor step; codes as om_step. The update may reset continuous states (the
   integrators' resets): om_major writes the state it leaves back into x */
int om_major(double t, double *x) {
  memcpy(&rtX, x, sizeof(X)); t_now = t;
  set_time(t, 1); rtS->dx = k1; MdlOutputs(0); rtS->t_last_output = t; MdlUpdate(0);
  memcpy(x, &rtX, sizeof(X));
  if (rtS->error) return 1;
  return rtS->stop_requested ? 2 : 0;
}
int om_derivs(double t, const double *x, double *dx) {
  memcpy(xt, x, sizeof(X)); derivatives_at(t, xt, dx);
  return rtS->error ? 1 : 0;
}
/* block outputs at the current state (a minor-step evaluation: after om_step they hold the
   last RK4 stage's) */
void om_refresh(void) { memcpy(xt, &rtX, sizeof(X)); derivatives_at(t_now, xt, k4); memcpy(&rtX, xt, sizeof(X)); }
double om_time(void) { return t_now; }
int om_nx(void) { return NX; }
int om_nb(void) { return (int)(sizeof(B) / sizeof(double)); }
double *om_x(void) { return (double *)&rtX; }
double *om_b(void) { return (double *)&rtB; }
double *om_p(void) { return (double *)&rtP; }
double *om_outputs(void) { return out126; }
const char *om_error(void) { return rtS->error; }
