#!/usr/bin/env bash
# Build a Linux run time of the original model's own generated code (Ramadan, Meischein &
# Reimann 2022; the authors' public repository Rachidramadan1990/FlexibleGait), for checking
# flexgait against it. Nothing of the authors' enters this repository: their source is read
# from AUTHORS_REPO (a clone or a bare git directory) into BUILD_DIR.
#   usage: tools/original_model/build.sh AUTHORS_REPO [BUILD_DIR]   (default BUILD_DIR: .original_model)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="${1:?usage: build.sh AUTHORS_REPO [BUILD_DIR]}"
out="${2:-$here/../../.original_model}"
mkdir -p "$out/include"
python3 "$here/prepare_source.py" "$repo" "$out"
cp "$here"/include/*.h "$out/include/"
# the MathWorks headers the generated code names: all stand in for by mwstub.h
for h in rtw_modelmap_simtarget.h sigstream_rtw.h fixedpoint.h raccel.h slsv_diagnostic_codegen_c_api.h \
         rt_logging_simtarget.h dt_info.h ext_work.h nesl_rtw.h mwmathutil.h blas.h rt_logging_mmi.h \
         slsa_sim_engine.h rtw_capi.h rtw_modelmap.h simstruc.h ext_types.h; do
  echo '#include "mwstub.h"' > "$out/include/$h"
done
mkdir -p "$out/include/simtarget"
for h in slSimTgtSigstreamRTW.h slSimTgtSlioCoreRTW.h slSimTgtSlioClientsRTW.h slSimTgtSlioSdiRTW.h slSimTgtSLExecSimBridge.h; do
  echo '#include "mwstub.h"' > "$out/include/simtarget/$h"
done
for h in pm_std.h sm_std.h ne_std.h ne_dae.h sm_ssci_run_time_errors.h sm_RuntimeDerivedValuesBundle.h; do
  echo '#include "simscape_stub.h"' > "$out/include/$h"
done
cp "$here/runtime.c" "$here/simscape_stub.c" "$out/"
cd "$out"
F="-O2 -fPIC -w -Iinclude -I."
gcc $F offsets.c -o offsets && ./offsets > names.txt
objs=()
for f in model_k ramadan_2021_data runtime simscape_stub rt_zcfcn rt_nonfinite rtGetInf rtGetNaN \
         ramadan_2021_5be9147a_1_deriv ramadan_2021_5be9147a_1_compOutputsKin ramadan_2021_5be9147a_1_compOutputsDyn \
         ramadan_2021_5be9147a_1_geometries; do
  gcc -c $F "$f.c" -o "$f.o" &
  objs+=("$f.o")
done
wait
gcc -shared -o original_model.so "${objs[@]}" -lm
echo "built $out/original_model.so"
