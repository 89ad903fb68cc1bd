# Sourced by the scripts (not run): the repository root as ROOT, made the
# current folder, the build jobs as JOBS (FACERIG_JOBS, default the number of
# cores), and in_root for folders given relative to the root.
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT" || exit 1
JOBS="${FACERIG_JOBS:-$(nproc 2>/dev/null || echo 2)}"

# in_root PATH: PATH as it is when absolute, else under ROOT.
in_root() {
  if [[ "$1" == /* ]]; then echo "$1"; else echo "$ROOT/$1"; fi
}
