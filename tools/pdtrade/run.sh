#!/bin/sh
# pdtrade: accuracy-versus-cost sweeps over delta and m (see README.md).
#   tools/pdtrade/run.sh [SCENE.in] --mode delta|m|deltam|grid --delta LIST --m LIST [options]
# Environment: PYTHON (default /usr/bin/python3, which has numpy and matplotlib),
#              LMP (LAMMPS binary, default: the lmp that tools/find-lmp prints),
#              MPIRUN (default mpirun). Output: tools/pdtrade/out/<scene>-<mode>-<stamp>/.
PY=${PYTHON:-/usr/bin/python3}
if [ "$(id -u)" = 0 ]; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
fi
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-1}
exec "$PY" "$(dirname "$0")/pdtrade.py" "$@"
