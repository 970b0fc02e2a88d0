/* The Simscape Multibody run-time functions the original's generated multibody code calls,
   declared with the argument meaning found by testing (tools/original_model/README.md). */
#ifndef FLEXGAIT_SIMSCAPE_STUB_H
#define FLEXGAIT_SIMSCAPE_STUB_H
#include <stddef.h>
typedef const char *PmfMessageId;
typedef struct { double *mValues; } RdvDoubles;
typedef struct { int *mValues; } RdvInts;
typedef struct { RdvDoubles mDoubles; RdvInts mInts; } RuntimeDerivedValuesBundle;
typedef void NeuDiagnosticManager;
typedef struct { double x[3]; } pm_math_Vector3;
typedef struct { double q[4]; double d[3]; } pm_math_Transform3;   /* quaternion (w, x, y, z), then translation */
typedef struct { double a[6]; } pm_math_SpatialVector;              /* angular, then linear */
typedef struct { double x, y, z; } sm_core_compiler_Brick;           /* full extents */
typedef struct { double r; } sm_core_compiler_Sphere;
typedef double real_T;
double pmf_get_inf(void);
void pm_math_Vector3_cross_ra(const double *a, const double *b, double *o);
double pm_math_Vector3_dot_ra(const double *a, const double *b);
void pm_math_Quaternion_xform_ra(const double *q, const double *v, double *o);
void pm_math_Quaternion_inverseXform_ra(const double *q, const double *v, double *o);
void pm_math_Quaternion_compose_ra(const double *a, const double *b, double *o);
void pm_math_Quaternion_compDeriv_ra(const double *q, const double *w, double *o);
void pm_math_Matrix3x3_compose_ra(const double *a, const double *b, double *o);
void pm_math_Matrix3x3_composeTranspose_ra(const double *a, const double *b, double *o);
void pm_math_Matrix3x3_xform_ra(const double *a, const double *v, double *o);
void pm_math_Matrix3x3_preCross_ra(const double *a, const double *v, double *o);
void pm_math_Matrix3x3_postCross_ra(const double *a, const double *v, double *o);
int factorSymmetricPosDef(const double *a, int n, double *out);
void solveSymmetricPosDef(const double *a, const double *b, int n, int m, double *x, double *work);
double sm_core_compiler_computeProximityInfoBrickSphere(const sm_core_compiler_Brick *b, const sm_core_compiler_Sphere *s,
   pm_math_Transform3 *tb, pm_math_Transform3 *ts, pm_math_Vector3 *o1, pm_math_Vector3 *o2, pm_math_Vector3 *o3, pm_math_Vector3 *o4);
double sm_core_compiler_computeSignedDistanceBrickSphere(const sm_core_compiler_Brick *b, const sm_core_compiler_Sphere *s,
   pm_math_Transform3 *tb, pm_math_Transform3 *ts);
void sm_core_compiler_computeContactWrenches(int a, int b, double *dist, const pm_math_Vector3 *v1, const pm_math_Vector3 *v2,
   const pm_math_Vector3 *v3, const pm_math_Vector3 *v4, const pm_math_Transform3 *t1, const pm_math_Transform3 *t2,
   const pm_math_Transform3 *t3, const pm_math_Transform3 *t4, const void *n1, const pm_math_SpatialVector *vel,
   int c, int d, double k, double bdamp, double w, double muk, double A, double vs, const void *n2, const void *n3,
   const void *n4, pm_math_SpatialVector *out);
PmfMessageId sm_ssci_recordRunTimeError(const char *a, const char *b, NeuDiagnosticManager *m);
#endif
