#!/usr/bin/env bash
# compare.sh MPIRUN SCANPLANE -- `mpirun -np N scanplane render|fringe`
# writes the files of the plain run, byte for byte, for N = 1, 2, 3
# (oversubscribed on a 2-core machine), with 1 or 2 threads per rank:
#   render  the built-in tumbling cubes, frames 0-4 (uneven over 2 and 3
#           ranks), small display; every file, and index.html without its
#           stage timings (wall-clock times differ from run to run);
#           then fewer frames than ranks (the ranks share each frame's
#           scanplanes, render_share.c): one frame on 2 and 3 ranks, streamed
#           on 3, streamed in 2 rounds of bands on 2, two boxes that begin a
#           rank's band after an empty line, and 2 frames of a 2-line
#           display on 3 ranks (a rank with no lines);
#   fringe  a frame's point file -> .npy .png .raw + sidecars and --field,
#           16 scanplanes (uneven blocks), and 2 scanplanes on 3 ranks (a
#           rank with no work).
# It also checks that the ranks really shared the work (the run says so),
# so that N copies of a one-process run cannot pass.  Registered by
# cmake/mpi.cmake when MPI is found.
set -euo pipefail
mpirun=$1
sp=$2
work=${SP_BINARY_DIR:-.}/mpi_compare
rm -rf "$work"
mkdir -p "$work"
cd "$work"
# OpenMPI in a sandbox: run as root, more ranks than cores, shared memory
# only, no remote launcher.
export OMPI_MCA_plm_rsh_agent= OMPI_MCA_btl=self,vader OMPI_MCA_btl_vader_single_copy_mechanism=none
export OMPI_MCA_rmaps_base_oversubscribe=1
mpi() { "$mpirun" --allow-run-as-root --oversubscribe -np "$@"; }
small="--set preset=mark1 --set scanplanes=16 --set samples=4096"
fail=0

# files of $1 and $2 identical (index.html without its timings)
same_tree() { # A B [MIN_FILES]
  local a=$1 b=$2 min=${3:-10} f n
  n=$(ls "$a" | wc -l)
  [ "$n" -gt "$min" ] || { echo "FAIL: $a holds only $n files"; return 1; }
  [ "$(ls "$a")" = "$(ls "$b")" ] || { echo "FAIL: $a and $b hold other files"; diff <(ls "$a") <(ls "$b") | head; return 1; }
  for f in $(ls "$a"); do
    if [ "$f" = index.html ]; then
      cmp -s <(sed '/<section id="timings">/,/<\/section>/d' "$a/$f") \
             <(sed '/<section id="timings">/,/<\/section>/d' "$b/$f") ||
        { echo "FAIL: $b/$f differs from the plain run"; return 1; }
    else
      cmp "$a/$f" "$b/$f" || { echo "FAIL: $b/$f differs from the plain run"; return 1; }
    fi
  done
}

"$sp" render -o plain --frames 0-4 $small --threads 1 -q
grep -q '<section id="timings">' plain/index.html || { echo "FAIL: no timings section"; exit 1; }
for run in 1:2 2:1 3:2; do
  np=${run%:*} th=${run#*:}
  {
    mpi $np "$sp" render -o r${np}t$th --frames 0-4 $small --threads $th 2>r${np}t$th.log ||
      { echo "FAIL: render on $np ranks"; cat r${np}t$th.log; fail=1; continue; }
    if [ $np -gt 1 ] && ! grep -q "shared by the MPI processes" r${np}t$th.log; then
      echo "FAIL: render on $np ranks did not share the frames"; cat r${np}t$th.log; fail=1
    fi
    same_tree plain r${np}t$th || fail=1
  }
done

# fewer frames than ranks: the frame's scanplanes shared (render_share.c)
one() { # NAME FRAMES DISPLAY EXTRA... (ranks: $nps)
  local name=$1 frames=$2 disp=$3
  shift 3
  "$sp" render -o ${name}_plain --frames $frames $disp --threads 2 -q "$@"
  for np in ${nps:-2 3}; do
    mpi $np "$sp" render -o ${name}_$np --frames $frames $disp --threads 1 "$@" 2>${name}_$np.log ||
      { echo "FAIL: $name on $np ranks"; cat ${name}_$np.log; fail=1; continue; }
    grep -q "scanplanes shared by the MPI processes" ${name}_$np.log ||
      { echo "FAIL: $name on $np ranks did not share the scanplanes"; cat ${name}_$np.log; fail=1; }
    same_tree ${name}_plain ${name}_$np 5 || fail=1
  done
}
one one1 2 "$small"
nps=3 one one1s 2 "$small" --stream --clip 1 --png-bits 16
# Mark I lines, bands of 16: the streamed run takes 2 rounds of 2 bands on 2
# ranks
nps=2 one one1r 1 "--set preset=mark1 --set scanplanes=40 --set samples=32768" --stream --no-preview
# a box whose first line (8 at y = -3, 6 at y = -1) begins the band of rank
# 1 (of 2; of 3) after an empty line: rank 0 must name the scanplane in the
# point file
box() {
  cat >box$1.yaml <<EOF
display: {preset: mark1, scanplanes: 16, samples: 4096, scanplane_spacing_mm: 1}
lights: [{ambient: 1.0}]
objects:
  - model: {shape: box, size: [8, 5, 8]}
    transform: [{rotate: {axis: y, deg: 30}}, {translate: [0, $1, -36]}]
    representation: wireframe
EOF
}
box -3
box -1
nps=2 one edge2 0 "" box-3.yaml --no-preview
nps=3 one edge3 0 "" box-1.yaml --no-preview --stream
grep -q "^scanplane 8$" edge2_plain/frame_0000.hiro && grep -q "^scanplane 6$" edge3_plain/frame_0000.hiro ||
  { echo "FAIL: the boxes do not begin where the bands do"; fail=1; }
# 2 frames on 3 ranks, 2 lines (a rank with no lines)
nps=3 one one2l 2-3 "--set preset=mark1 --set scanplanes=2 --set samples=4096" --allow-empty
# a shared frame that rank 0 cannot write (its point file's name is a
# folder): every rank fails, mpirun exits non-zero, none of its files appear
for st in "" --stream; do
  rm -rf bad && mkdir -p bad/frame_0002.hiro
  if mpi 3 "$sp" render -o bad --frames 2 $small --threads 1 $st 2>bad.log; then
    echo "FAIL: a shared frame that cannot be written succeeded ($st)"; fail=1
  fi
  grep -q "frame_0002.hiro: cannot rename into place" bad.log ||
    { echo "FAIL: no message naming the point file ($st)"; cat bad.log; fail=1; }
  [ "$(ls bad)" = frame_0002.hiro ] || { echo "FAIL: a failed shared frame left files ($st)"; ls bad; fail=1; }
done

pts=plain/frame_0002.hiro
fringe_into() { # DIR SCANPLANES THREADS LAUNCH...
  local dir=$1 lines=$2 th=$3
  shift 3
  mkdir -p "$dir"
  "$@" fringe "$pts" -o "$dir/f.npy" -o "$dir/f.png" -o "$dir/f.raw" --field "$dir/u.npy" \
    --set preset=mark1 --set scanplanes=$lines --set samples=4096 --threads $th 2>"$dir.log"
}
fringe_into fplain 16 1 "$sp"
# the lines 0 and 1 of the frame, for a 2-scanplane display (a line starts
# where the ordinals start again at 0)
awk '/^0 / && ++starts == 3 {exit} {print}' plain/frame_0002.hiro >two_lines.hiro
[ "$(grep -c '^0 ' two_lines.hiro)" = 2 ] || { echo "FAIL: no lines 0 and 1 in the point file"; exit 1; }
pts=two_lines.hiro fringe_into fplain2 2 1 "$sp"
for np in 1 2 3; do
  fringe_into f$np 16 2 mpi $np "$sp" || { echo "FAIL: fringe on $np ranks"; cat f$np.log; fail=1; continue; }
  if [ $np -gt 1 ] && ! grep -q "($np MPI processes)" f$np.log; then
    echo "FAIL: fringe on $np ranks did not share the lines"; cat f$np.log; fail=1
  fi
  for f in f.npy f.png f.raw f.json u.npy u.json; do
    cmp fplain/$f f$np/$f || { echo "FAIL: fringe on $np ranks: $f differs"; fail=1; }
  done
done
pts=two_lines.hiro fringe_into fidle 2 1 mpi 3 "$sp" || { echo "FAIL: fringe, 2 lines on 3 ranks"; cat fidle.log; fail=1; }
for f in f.npy f.png f.raw f.json u.npy u.json; do
  cmp fplain2/$f fidle/$f || { echo "FAIL: 2 lines on 3 ranks: $f differs"; fail=1; }
done
[ $fail = 0 ] && echo "mpi/compare: 1, 2 and 3 ranks wrote the plain run's bytes"
exit $fail
