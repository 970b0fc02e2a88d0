/* Zero-crossing event codes of rt_zcfcn.c. */
#ifndef SOLVER_ZC_STUB
#define SOLVER_ZC_STUB
typedef enum { SL_ZCS_EVENT_NUL = 0, SL_ZCS_EVENT_N2P = 0x01, SL_ZCS_EVENT_N2Z = 0x02, SL_ZCS_EVENT_Z2P = 0x04,
  SL_ZCS_EVENT_P2N = 0x08, SL_ZCS_EVENT_P2Z = 0x10, SL_ZCS_EVENT_Z2N = 0x20,
  SL_ZCS_EVENT_ALL_UP = 0x07, SL_ZCS_EVENT_ALL_DN = 0x38, SL_ZCS_EVENT_ALL = 0x3F } slZcEventType;
typedef enum { SL_ZCS_SIGN_ZERO = 0, SL_ZCS_SIGN_POS = 1, SL_ZCS_SIGN_NEG = 2 } slZcSignalSignType;
#endif
