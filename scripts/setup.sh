#!/usr/bin/env bash
# Installs the Debian 12 packages repose builds and tests with. Idempotent; needs root (or sudo).
set -euo pipefail
SUDO=""
if [ "$(id -u)" != 0 ]; then SUDO=sudo; fi
PACKAGES=(
  build-essential cmake git pkg-config
  libeigen3-dev nlohmann-json3-dev catch2 libcli11-dev zlib1g-dev
  python3 python3-vtk9   # examples/read_snapshots.py (Python VTK reads the snapshots)
  python3-dev pybind11-dev python3-numpy python3-matplotlib   # `import repose` (python/), examples/paper_point.py
  python3-jsonschema   # tests/python/test_schemas.py: the schemas as editors and validators read them
  libvtk9-dev libosmesa6-dev libglew-dev
  fonts-dejavu-core   # the plots' text: Greek letters (VTK's embedded Arial has none)
  mpi-default-dev mpi-default-bin   # OpenMPI: figure sets over ranks (mpirun)
  ffmpeg
  clang libclang-rt-14-dev   # libFuzzer, for scripts/fuzz.sh
  clang-format               # scripts/check_format.sh
)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  $SUDO apt-get update -qq
  # --no-install-recommends: lammps/paraview recommendations would remove libvtk9-dev.
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
