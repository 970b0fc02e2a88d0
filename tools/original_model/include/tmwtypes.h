/* The MathWorks scalar types, as the generated code uses them (x86-64). */
#ifndef TMWTYPES_STUB
#define TMWTYPES_STUB
#include <stdint.h>
#include <stddef.h>
typedef signed char int8_T; typedef unsigned char uint8_T; typedef short int16_T; typedef unsigned short uint16_T;
typedef int int32_T; typedef unsigned int uint32_T; typedef float real32_T; typedef double real64_T; typedef double real_T;
typedef double time_T; typedef unsigned char boolean_T; typedef int int_T; typedef unsigned int uint_T; typedef unsigned long ulong_T;
typedef char char_T; typedef unsigned char uchar_T; typedef char_T byte_T;
typedef struct { real_T re, im; } creal_T; typedef struct { real32_T re, im; } creal32_T;
typedef struct { int8_T re, im; } cint8_T; typedef struct { uint8_T re, im; } cuint8_T; typedef struct { int16_T re, im; } cint16_T;
typedef struct { uint16_T re, im; } cuint16_T; typedef struct { int32_T re, im; } cint32_T; typedef struct { uint32_T re, im; } cuint32_T;
typedef long long int64_T_dummy;
#endif
