/* Simscape Multibody run-time functions for the original's generated multibody code.

   Conventions, each fixed by a test against MuJoCo (README.md): 3x3 matrices row-major;
   preCross(A, v) = [v]x A, postCross(A, v) = A [v]x; quaternions (w, x, y, z) with the
   derivative 0.5 q (0, w_body); solveSymmetricPosDef takes B column-major. The contact wrench
   (Spatial Contact Force, one ground box and one point-like sphere): the law flexgait's
   contact.py has (the original's executable's), applied to the sphere's body as (torque about
   the body frame origin, force), both in body coordinates; vel is that body's spatial velocity
   (angular, linear at its origin) in body coordinates, t2 the sphere's frame in the body. */
#include "simscape_stub.h"
#include <math.h>
#include <string.h>
#include <stdio.h>

double g_contact_fw[8][3];   /* each sphere's force at the last call, world frame (x forward, y up, z right) */
static int g_cw_index = 0;

double pmf_get_inf(void) { return INFINITY; }
void pm_math_Vector3_cross_ra(const double *a, const double *b, double *o) {
  double t[3] = {a[1]*b[2]-a[2]*b[1], a[2]*b[0]-a[0]*b[2], a[0]*b[1]-a[1]*b[0]}; memcpy(o, t, sizeof t); }
double pm_math_Vector3_dot_ra(const double *a, const double *b) { return a[0]*b[0]+a[1]*b[1]+a[2]*b[2]; }
static void qmul(const double *a, const double *b, double *o) {
  double t[4] = {a[0]*b[0]-a[1]*b[1]-a[2]*b[2]-a[3]*b[3], a[0]*b[1]+a[1]*b[0]+a[2]*b[3]-a[3]*b[2],
                 a[0]*b[2]-a[1]*b[3]+a[2]*b[0]+a[3]*b[1], a[0]*b[3]+a[1]*b[2]-a[2]*b[1]+a[3]*b[0]}; memcpy(o, t, sizeof t); }
void pm_math_Quaternion_xform_ra(const double *q, const double *v, double *o) {
  double p[4] = {0, v[0], v[1], v[2]}, c[4] = {q[0], -q[1], -q[2], -q[3]}, t[4];
  qmul(q, p, t); qmul(t, c, t); o[0] = t[1]; o[1] = t[2]; o[2] = t[3]; }
void pm_math_Quaternion_inverseXform_ra(const double *q, const double *v, double *o) {
  double c[4] = {q[0], -q[1], -q[2], -q[3]}; pm_math_Quaternion_xform_ra(c, v, o); }
void pm_math_Quaternion_compose_ra(const double *a, const double *b, double *o) { qmul(a, b, o); }
void pm_math_Quaternion_compDeriv_ra(const double *q, const double *w, double *o) {
  double p[4] = {0, w[0], w[1], w[2]}, t[4]; qmul(q, p, t); for (int i = 0; i < 4; i++) o[i] = 0.5 * t[i]; }
void pm_math_Matrix3x3_compose_ra(const double *a, const double *b, double *o) {
  double t[9]; for (int i = 0; i < 3; i++) for (int j = 0; j < 3; j++) { double s = 0; for (int k = 0; k < 3; k++) s += a[3*i+k] * b[3*k+j]; t[3*i+j] = s; }
  memcpy(o, t, sizeof t); }
void pm_math_Matrix3x3_composeTranspose_ra(const double *a, const double *b, double *o) {
  double t[9]; for (int i = 0; i < 3; i++) for (int j = 0; j < 3; j++) { double s = 0; for (int k = 0; k < 3; k++) s += a[3*i+k] * b[3*j+k]; t[3*i+j] = s; }
  memcpy(o, t, sizeof t); }
void pm_math_Matrix3x3_xform_ra(const double *a, const double *v, double *o) {
  double t[3]; for (int i = 0; i < 3; i++) t[i] = a[3*i]*v[0] + a[3*i+1]*v[1] + a[3*i+2]*v[2]; memcpy(o, t, sizeof t); }
static void cross_matrix(const double *v, double *c) {
  double t[9] = {0, -v[2], v[1], v[2], 0, -v[0], -v[1], v[0], 0}; memcpy(c, t, sizeof t); }
void pm_math_Matrix3x3_preCross_ra(const double *a, const double *v, double *o) { double c[9]; cross_matrix(v, c); pm_math_Matrix3x3_compose_ra(c, a, o); }
void pm_math_Matrix3x3_postCross_ra(const double *a, const double *v, double *o) { double c[9]; cross_matrix(v, c); pm_math_Matrix3x3_compose_ra(a, c, o); }

static int cholesky(const double *a, int n, double *l) {
  for (int j = 0; j < n; j++) {
    double s = a[j*n+j]; for (int k = 0; k < j; k++) s -= l[j*n+k] * l[j*n+k];
    if (!(s > 0)) return 1;
    l[j*n+j] = sqrt(s);
    for (int i = j + 1; i < n; i++) { double t = a[i*n+j]; for (int k = 0; k < j; k++) t -= l[i*n+k] * l[j*n+k]; l[i*n+j] = t / l[j*n+j]; }
  }
  return 0;
}
/* a positive-definiteness check only: the generated code divides by a 1x1 "factored" value
   directly, so A must stay as it is */
int factorSymmetricPosDef(const double *a, int n, double *out) { double l[64]; (void)out; return cholesky(a, n, l); }
void solveSymmetricPosDef(const double *a, const double *b, int n, int m, double *x, double *work) {
  double l[64], y[8]; (void)work; cholesky(a, n, l);
  for (int c = 0; c < m; c++) {
    for (int i = 0; i < n; i++) { double s = b[i + n*c]; for (int k = 0; k < i; k++) s -= l[i*n+k] * y[k]; y[i] = s / l[i*n+i]; }
    for (int i = n - 1; i >= 0; i--) { double s = y[i]; for (int k = i + 1; k < n; k++) s -= l[k*n+i] * y[k]; y[i] = s / l[i*n+i]; }
    for (int i = 0; i < n; i++) x[i + n*c] = y[i];
  }
}
/* signed distance of the sphere to the box's top face (the only face a foot reaches) */
double sm_core_compiler_computeSignedDistanceBrickSphere(const sm_core_compiler_Brick *b, const sm_core_compiler_Sphere *s,
   pm_math_Transform3 *tb, pm_math_Transform3 *ts) {
  double d[3] = {ts->d[0]-tb->d[0], ts->d[1]-tb->d[1], ts->d[2]-tb->d[2]}, p[3];
  pm_math_Quaternion_inverseXform_ra(tb->q, d, p);
  return p[1] - b->y / 2 - s->r; }
double sm_core_compiler_computeProximityInfoBrickSphere(const sm_core_compiler_Brick *b, const sm_core_compiler_Sphere *s,
   pm_math_Transform3 *tb, pm_math_Transform3 *ts, pm_math_Vector3 *o1, pm_math_Vector3 *o2, pm_math_Vector3 *o3, pm_math_Vector3 *o4) {
  memcpy(o1->x, ts->d, sizeof o1->x); memset(o2, 0, sizeof *o2); memset(o3, 0, sizeof *o3); memset(o4, 0, sizeof *o4);
  return sm_core_compiler_computeSignedDistanceBrickSphere(b, s, tb, ts); }
static void quat_matrix(const double *q, double R[9]) {
  double e[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (int c = 0; c < 3; c++) { double o[3]; pm_math_Quaternion_xform_ra(q, e[c], o); for (int r = 0; r < 3; r++) R[3*r+c] = o[r]; } }
void sm_core_compiler_computeContactWrenches(int a, int b, double *dist, const pm_math_Vector3 *v1, const pm_math_Vector3 *v2,
   const pm_math_Vector3 *v3, const pm_math_Vector3 *v4, const pm_math_Transform3 *t1, const pm_math_Transform3 *t2,
   const pm_math_Transform3 *t3, const pm_math_Transform3 *t4, const void *n1, const pm_math_SpatialVector *vel,
   int c, int d, double k, double bdamp, double w, double muk, double A, double vs, const void *n2, const void *n3,
   const void *n4, pm_math_SpatialVector *out) {
  (void)a; (void)b; (void)v1; (void)v2; (void)v3; (void)v4; (void)t1; (void)t3; (void)n1; (void)c; (void)d; (void)n2; (void)n3; (void)n4;
  int idx = g_cw_index++ % 8;
  memset(out, 0, sizeof *out); memset(g_contact_fw[idx], 0, sizeof g_contact_fw[idx]);
  double pen = -*dist;
  if (!(pen > 0)) return;
  double Rs[9], Rt[9], Rb[9];         /* sphere in the world, sphere in its body, body in the world */
  quat_matrix(t4->q, Rs); quat_matrix(t2->q, Rt);
  for (int i = 0; i < 3; i++) for (int j = 0; j < 3; j++) { double s = 0; for (int l = 0; l < 3; l++) s += Rs[3*i+l] * Rt[3*j+l]; Rb[3*i+j] = s; }
  const double *r = t2->d, *om = vel->a, *vo = vel->a + 3;
  double vb[3] = {vo[0] + om[1]*r[2] - om[2]*r[1], vo[1] + om[2]*r[0] - om[0]*r[2], vo[2] + om[0]*r[1] - om[1]*r[0]};
  double vw[3]; for (int i = 0; i < 3; i++) vw[i] = Rb[3*i]*vb[0] + Rb[3*i+1]*vb[1] + Rb[3*i+2]*vb[2];
  double x = pen / w; if (x > 1) x = 1;
  double fn = x * x * (3 - 2 * x) * (k * pen - bdamp * vw[1]);    /* world y is up */
  if (fn < 0) fn = 0;
  double vt = sqrt(vw[0]*vw[0] + vw[2]*vw[2]), u = vt / vs;
  double mu = muk * tanh(2 * u) + A * (exp(-(u - 1) * (u - 1)) - exp(-(u + 1) * (u + 1)));
  double Fw[3] = {-mu * fn * vw[0] / (vt + 1e-12), fn, -mu * fn * vw[2] / (vt + 1e-12)};
  double Fb[3]; for (int i = 0; i < 3; i++) Fb[i] = Rb[i]*Fw[0] + Rb[3+i]*Fw[1] + Rb[6+i]*Fw[2];
  out->a[0] = r[1]*Fb[2] - r[2]*Fb[1]; out->a[1] = r[2]*Fb[0] - r[0]*Fb[2]; out->a[2] = r[0]*Fb[1] - r[1]*Fb[0];
  out->a[3] = Fb[0]; out->a[4] = Fb[1]; out->a[5] = Fb[2];
  memcpy(g_contact_fw[idx], Fw, sizeof Fw);
}
PmfMessageId sm_ssci_recordRunTimeError(const char *a, const char *b, NeuDiagnosticManager *m) { (void)m; fprintf(stderr, "%s: %s\n", a, b); return a; }
