/* Stand-ins for the MathWorks run-time headers the generated model source includes: the types,
   the simulation-structure queries it makes and the Simscape engine interface (runtime.c). */
#ifndef MWSTUB_H
#define MWSTUB_H
#include <stdint.h>
#include <stddef.h>
#include <stdbool.h>
#include <limits.h>
#include <math.h>
#include <string.h>
#include <stdlib.h>
#include <stdio.h>
#include "tmwtypes.h"
#define MAX_int32_T ((int32_T)(2147483647))
#define MIN_int32_T ((int32_T)(-2147483647-1))
#define MAX_uint32_T ((uint32_T)(0xFFFFFFFFU))
#define MAX_int8_T ((int8_T)(127))
#define MIN_int8_T ((int8_T)(-128))
#define MAX_uint8_T ((uint8_T)(255U))
#define MAX_int16_T ((int16_T)(32767))
#define MIN_int16_T ((int16_T)(-32768))
#define MAX_uint16_T ((uint16_T)(65535U))
typedef size_t mwIndex; typedef size_t mwSize; typedef ptrdiff_t mwSignedIndex;
typedef int fcn_call_T; typedef int action_T;
typedef struct mxArray_tag mxArray;
typedef struct { int dummy; } rtwCAPI_ModelMappingInfo, rtwCAPI_ModelMappingStaticInfo, rtInportTUtable, ssExecutionInfo,
  RTWExtModeInfo, RTWLogInfo, RTWLogSignalInfo, DataTypeTransition, DataTypeTransitionTable, DataTypeInfo, ssSolverInfo_dummy,
  ssPeriodicStatesInfo, ssNonContDerivSigInfo, ssJacobianPerturbationBounds, LogVar, StructLogVar;
typedef void *RTWPreprocessingFcnPtr; typedef void *LogSignalPtrsType;
typedef int sysRanDType;
struct _ssMdlInfo { int dummy; };
/* the Simscape engine interface (what the model's source reads and writes) */
typedef struct { size_t mN; double *mX; } NeRealVector;
typedef struct { size_t mN; int *mX; } NeIntVector;
typedef struct { size_t mN; boolean_T *mX; } NeBoolVector;
typedef struct {
  NeRealVector mTime, mContStates, mDiscStates, mInputValues, mOutputs, mDx, mTolerances, mNumjacDxLo, mNumjacDxHi;
  NeIntVector mModeVector, mInputOffsets; NeBoolVector mSampleHits;
  boolean_T mFoundZcEvents, mIsMajorTimeStep, mIsSolverAssertCheck, mIsSolverCheckingCIC, mIsComputingJacobian, mIsEvaluatingF0,
    mIsSolverRequestingReset, mIsOkayToUpdateMode, mIsFundamentalSampleHit, mCstateHasChanged;
} NeslSimulationDataData;
typedef struct { NeslSimulationDataData *mData; } NeslSimulationData;
typedef struct { int mSolverType; double mSolverTolerance; boolean_T mVariableStepSolver, mIsUsingODEN; double mFixedStepSize, mStartTime;
  boolean_T mLoadInitialState, mUseSimState, mLinTrimCompile; int mLoggingMode; double mRTWModifiedTimeStamp; } NeModelParameters;
typedef struct NeslSimulator_tag { int which; } NeslSimulator;
typedef struct { int dummy; } NeuDiagnosticManager, NeuDiagnosticTree;
enum { NESL_SIM_DERIVATIVES = 1, NESL_SIM_NUMJAC_DX_BOUNDS, NESL_SIM_OUTPUTS, NESL_SIM_UPDATE };
#define NE_SOLVER_TYPE_DAE 0
#define SSC_LOGGING_NONE 0
NeslSimulator *nesl_lease_simulator(const char *name, int which, int x);
NeslSimulationData *nesl_create_simulation_data(void);
int nesl_initialize_simulator(NeslSimulator *s, const NeModelParameters *p, NeuDiagnosticManager *m);
int ne_simulator_method(NeslSimulator *s, int method, NeslSimulationData *d, NeuDiagnosticManager *m);
#define nesl_save_simdata NULL
#define nesl_restore_simdata NULL
NeuDiagnosticManager *rtw_create_diagnostics(void);
#define neu_diagnostic_manager_get_initial_tree(m) ((NeuDiagnosticTree *)(m))
#define rtw_diagnostics_msg(t) ((char *)"simscape error")
#define error_buffer_is_empty(e) ((e) == NULL)
#define pointer_is_null(p) ((p) == NULL)
#define neu_destroy_diagnostic_manager(m) ((void)0)
#define nesl_destroy_simulation_data(d) ((void)0)
#define nesl_erase_simulator(n) ((void)0)
#define nesl_destroy_registry() ((void)0)
void ramadan_2021_5be9147a_1_gateway(void);
/* the simulation structure: the few things the model asks for */
typedef struct { boolean_T foundContZcEvents; } ssSolverInfo;
typedef struct { struct { unsigned solverAssertCheck; } mdlFlags; void *rtwLogInfo; } ssMdlInfo;
typedef struct SimStruct_tag {
  double t, tstart, tfinal;
  int major;
  int sample_hit[8];
  double task_time[8];
  int stop_requested;
  const char *error;
  double *dx;
  double t_last_output;
  ssSolverInfo solver; ssMdlInfo mdl; boolean_T cont_disabled[256];
  double xpert_min[256], xpert_max[256];
} SimStruct;
extern SimStruct *const rtS;
#define ssGetT(S) ((S)->t)
#define ssGetTStart(S) ((S)->tstart)
#define ssGetTFinal(S) ((S)->tfinal)
#define ssGetTaskTime(S, i) ((S)->t)
#define ssIsMajorTimeStep(S) ((S)->major)
#define ssIsMinorTimeStep(S) (!(S)->major)
#define ssIsSampleHit(S, st, tid) ((S)->sample_hit[st])
#define ssGetTimeOfLastOutput(S) ((S)->t_last_output)
#define ssGetdX(S) ((S)->dx)
#define ssSetStopRequested(S, v) ((S)->stop_requested = (v))
#define ssSetBlockStateForSolverChangedAtMajorStep(S) ((void)0)
#define ssGetErrorStatus(S) ((S)->error)
#define ssSetErrorStatus(S, m) ((S)->error = (m))
#define ssGetEvaluatingF0ForJacobian(S) 0
#define ssIsSolverComputingJacobian(S) 0
#define ssIsSolverRequestingReset(S) 0
#define ssIsSolverCheckingCIC(S) 0
#define ssIsFirstInitCond(S) 1
#define ssGetGlobalInitialStatesAvailable(S) 0
#define slIsRapidAcceleratorSimulating() 0
#define ssGetRTWSolverInfo(S) (&(S)->solver)
#define ssGetMdlInfoPtr(S) (&(S)->mdl)
#define ssGetContStateDisabled(S) ((S)->cont_disabled)
#define ssGetJacobianPerturbationBoundsMaxVec(S) ((void *)(S)->xpert_max)
#define ssGetJacobianPerturbationBoundsMinVec(S) ((void *)(S)->xpert_min)
#define ssGetLogOutput(S) 0
#define ssGetRTWLogInfo(S) NULL
#define ssGetRootSS(S) (S)
#define rtliGetLoggingInterval(x) 0
#define rtwTimeInLoggingInterval(a, b) 0
#define rt_UpdateLogVar(a, b, c) ((void)0)
#define rt_UpdateStructLogVar(a, b, c) ((void)0)
#define rt_CreateLogVar(...) ((void *)1)
#define rt_CreateStructLogVar(...) ((void *)1)
#define rt_GetISigstreamManager(S) NULL
#define rtwISigstreamManagerGetInputIsInDatasetFormat(a, b) ((void)0)
#define slsaSaveRawMemoryForSimTargetOP(...) ((void)0)
#define NO_LOGVALDIMS NULL
#define UNUSED_PARAMETER(x) (void)(x)
#define muDoubleScalarAbs fabs
#define muDoubleScalarAcos acos
#define muDoubleScalarAsin asin
#define muDoubleScalarAtan atan
#define muDoubleScalarAtan2 atan2
#define muDoubleScalarCos cos
#define muDoubleScalarSin sin
#define muDoubleScalarExp exp
#define muDoubleScalarFloor floor
#define muDoubleScalarCeil ceil
#define muDoubleScalarIsInf isinf
#define muDoubleScalarIsNaN isnan
#define muDoubleScalarMax fmax
#define muDoubleScalarMin fmin
#define muDoubleScalarPower pow
#define muDoubleScalarRem fmod
#define muDoubleScalarSqrt sqrt
#define muDoubleScalarRound round
static inline double muDoubleScalarSign(double x) { return x > 0 ? 1.0 : (x < 0 ? -1.0 : (x == 0 ? 0.0 : x)); }
void dgemv(const char *trans, const ptrdiff_t *m, const ptrdiff_t *n, const double *alpha, const double *a, const ptrdiff_t *lda,
           const double *x, const ptrdiff_t *incx, const double *beta, double *y, const ptrdiff_t *incy);
#define utMalloc malloc
#define utFree free
#define srUpdateBC(x) ((void)0)
#define srClearBC(x) ((void)0)
#endif
