#!/usr/bin/env bash
# omnisim report and omnisim merge's plots (docs/reports.md), one case per ctest test:
#   tests/report/report_test.sh CASE OMNISIM SOURCE_DIR WORK_DIR
# CASE: RunPage, SweepPageAndPlots, BadInput, MissingMatplotlib, PaperFigures, HeadlessChromium. WORK_DIR is
# emptied first and kept afterwards (HeadlessChromium's screenshots stay there).
set -euo pipefail
case_name=$1
omnisim=$2
source_dir=$3
work=$4
python=/usr/bin/python3
rm -rf "$work"
mkdir -p "$work"
cd "$work"

fail() { echo "FAIL: $*" >&2; exit 1; }
# expect_exit CODE PATTERN COMMAND...: the command exits CODE and its stderr holds PATTERN.
expect_exit() {
  local code=$1 pattern=$2
  shift 2
  set +e
  "$@" > out.txt 2> err.txt
  local got=$?
  set -e
  [[ $got == "$code" ]] || { cat out.txt err.txt >&2; fail "exit $got, not $code: $*"; }
  grep -qF -- "$pattern" err.txt || { cat err.txt >&2; fail "stderr lacks '$pattern': $*"; }
}
contains() { grep -qF -- "$2" "$1" || fail "$1 lacks '$2'"; }
# The gamallo_domus_path run of 1.5 s: one ceiling image (t = 0.5 s), a frame written, scored
# estimates, a paper section (docs/results/gamallo.md).
make_run() {
  "$omnisim" run gamallo_domus_path --duration 1.5 --out "$1" --no-progress > /dev/null
}
# 2 x 2 cells of waypoint_odometry, 2 seeds each: 8 jobs of 0.1 s.
make_sweep() {
  cat > sweep.yaml <<YAML
scenario: waypoint_odometry
seeds: [1, 2]
axes:
  robots.r1.odometry.translation_variance_per_metre: [0.0001, 0.0016]
  robots.r1.controller.speed: [0.8, 1.5]
$2
YAML
  "$omnisim" sweep sweep.yaml --out "$1" --jobs 2 --no-progress > /dev/null
  "$omnisim" merge "$1" > merge.txt
}

case $case_name in
RunPage)
  make_run run
  "$omnisim" report run --out report.html > out.txt
  contains out.txt "wrote report.html"
  for s in "<h2>Scenario</h2>" "<h2>Expectations</h2>" "<h2>Trajectory over the map</h2>" \
           "<h2>Error over time</h2>" "<h2>Sample frames</h2>" "<h2>The paper's tables</h2>" "<h2>Timing</h2>" \
           "guide.ceiling_000000.png" "t = 0.5000 s. What the stages found: gamallo.global:" \
           "docs/results/gamallo.md" "The paper&#x27;s experiment: <code>gamallo_domus_path</code>" \
           "gamallo.global.position_error_m.mean</td><td>&lt;= 0.1" "<h3>This run's scored estimates</h3>" \
           '<td><code>gamallo.paper</code></td><td class="num">1</td>'; do
    contains report.html "$s"
  done
  # Every image inline: trajectory, error plot, the frame; no reference outside the page.
  [[ $(grep -o 'src="data:image/png;base64,' report.html | wc -l) == 3 ]] || fail "not 3 inline images"
  ! grep -q 'src="[^d]' report.html || fail "an image not inline"
  [[ $(ls -A | grep -c -v -e '^run$' -e '^out.txt$' -e '^report.html$') == 0 ]] || { ls -A; fail "files left beside the report"; }
  # The trajectory is drawn from world.json over the map (matplotlib); a run writes no
  # trajectory.png. A run of an older omnisim has one and no world.json: the page shows that PNG.
  contains report.html 'alt="trajectory over the map"'
  [[ ! -e run/trajectory.png ]] || fail "the run wrote a trajectory.png (docs/scenarios.md: it draws none)"
  "$python" "$source_dir/report/omnisim_report.py" trajectory run --out traj.png > /dev/null
  "$python" -c "import base64, sys; sys.exit(base64.b64encode(open('traj.png', 'rb').read()).decode() not in open('report.html').read())" ||
    fail "omnisim_report.py trajectory draws another figure than the page's"
  rm traj.png
  cp -r run old_run && rm old_run/world.json
  cp "$source_dir/docs/images/default_trajectory.png" old_run/trajectory.png  # any PNG stands for the old sketch
  traj=$(base64 -w0 old_run/trajectory.png)
  "$omnisim" report old_run --out old.html > /dev/null
  grep -qF "$traj" old.html || fail "without world.json the page lacks the run's trajectory.png"
  contains old.html "the run has no world.json to draw the map from"
  printf '{"format": "omnisim_world_map",\n "shapes": [oops]}\n' > old_run/world.json
  expect_exit 2 "old_run/world.json:2: not valid JSON" "$omnisim" report old_run --out old2.html
  [[ ! -e old2.html ]] || fail "a page was written from a corrupt world.json"
  rm -r old_run old.html
  # The same run gives the same bytes.
  "$omnisim" report run --out again.html > /dev/null
  cmp report.html again.html
  # A missed expectation is marked.
  "$omnisim" run waypoint_odometry --duration 2 --out short --no-progress > /dev/null 2>&1 || true
  "$omnisim" report short --out short.html > /dev/null
  grep -q '<tr class="missed"><td>control.courses_done</td><td>&gt;= 1</td><td class="num">0</td><td class="result">MISSED</td>' short.html ||
    fail "control.courses_done not MISSED in short.html"
  contains short.html "No frames: the scenario writes none"
  echo "run page: every section, 3 inline images, the same bytes twice, a missed expectation marked"
  ;;
SweepPageAndPlots)
  make_sweep sweep "plots: [localization.position_error_m.final, control.goal_error_m]"
  contains merge.txt "wrote 4 plots into sweep/plots"
  for m in localization.position_error_m.final control.goal_error_m; do
    for a in robots.r1.odometry.translation_variance_per_metre robots.r1.controller.speed; do
      "$python" -c "import sys, matplotlib.image as i; a = i.imread(sys.argv[1]); assert a.shape[0] > 300 and a.shape[1] > 500, a.shape" \
        "sweep/plots/${m}__vs__${a}.png"
    done
  done
  printf 'localization.position_error_m.final\ncontrol.goal_error_m\n' | cmp - sweep/plots/metrics.txt
  # The plots are the same bytes when merged again.
  cp -r sweep/plots plots1
  "$omnisim" merge sweep > /dev/null
  diff -r plots1 sweep/plots
  "$omnisim" report sweep --out report.html > /dev/null
  contains report.html "<h2>Worst jobs</h2>"
  # The worst job of control.goal_error_m is the largest value in sweep.csv, linked to its page.
  worst=$("$python" -c "
import csv
rows = list(csv.DictReader(open('sweep/sweep.csv')))
print(max(rows, key=lambda r: (float(r['control.goal_error_m']), r['job']))['job'])")
  contains report.html "<h3>control.goal_error_m (higher is worse)</h3>"
  sed -n '/<h3>control.goal_error_m/,/<\/table>/p' report.html | grep -m1 -o 'report_jobs/[0-9]*\.html' |
    grep -qx "report_jobs/$worst.html" || fail "the first worst job is not $worst"
  for link in $(grep -o 'href="report_jobs/[0-9]*\.html"' report.html | sed 's/href="//; s/"$//' | sort -u); do
    [[ -f $link ]] || fail "the link $link has no page"
    contains "$link" '<a href="../report.html">back to the sweep</a>'
    job=$(basename "$link" .html)
    contains "$link" "<code>$work/sweep/jobs/$job/scenario.yaml</code>"  # the job's own scenario
  done
  [[ $(ls report_jobs | wc -l) -ge 5 ]] || fail "fewer than 5 job pages"
  [[ $(grep -o 'src="data:image/png;base64,' report.html | wc -l) == 4 ]] || fail "not 4 inline plots"
  "$omnisim" report sweep --out again.html > /dev/null
  cmp report.html <(sed 's/again_jobs/report_jobs/g; s/again\.html/report.html/g' again.html)
  # The default: the scenario's expect: metrics.
  cat > default.yaml <<YAML
scenario: waypoint_odometry
seeds: [1]
axes:
  robots.r1.controller.speed: [0.8, 1.5]
YAML
  "$omnisim" sweep default.yaml --out default --no-progress > /dev/null
  "$omnisim" merge default > merge.txt
  contains merge.txt "wrote 2 plots into default/plots"
  printf 'control.courses_done\nlocalization.position_error_m.max\n' | cmp - default/plots/metrics.txt
  # A metric the scenario does not produce, and one listed twice, are refused before anything runs.
  printf 'scenario: waypoint_odometry\nseeds: [1]\nplots: [control.goal_error_m, nope.m]\n' > bad.yaml
  expect_exit 2 "bad.yaml:3: plots[1]: 'nope.m' is no metric of the scenario" "$omnisim" sweep bad.yaml --out bad
  [[ ! -e bad ]] || fail "bad/ was written"
  printf 'scenario: waypoint_odometry\nseeds: [1]\nplots: [control.goal_error_m, control.goal_error_m]\n' > twice.yaml
  expect_exit 2 "twice.yaml:3: plots[1]: 'control.goal_error_m' is listed twice" "$omnisim" sweep twice.yaml --out twice
  printf 'scenario: waypoint_odometry\nseeds: [1]\nplots: []\n' > empty.yaml
  expect_exit 2 "empty.yaml:3: plots: must list at least one metric" "$omnisim" sweep empty.yaml --out empty
  # one_at_a_time: the base cell (its axes empty in summary.csv) is a band on every plot.
  printf 'scenario: waypoint_odometry\nseeds: [1, 2]\naxes:\n  robots.r1.controller.speed: [0.8, 1.5]\n  duration: [10, 12]\nsampling: one_at_a_time\nplots: [control.goal_error_m]\n' > oat.yaml
  "$omnisim" sweep oat.yaml --out oat --no-progress > /dev/null
  "$omnisim" merge oat > merge.txt
  contains merge.txt "wrote 2 plots into oat/plots"
  "$omnisim" report oat --out oat.html > /dev/null
  [[ $(grep -o 'src="data:image/png;base64,' oat.html | wc -l) == 2 ]] || fail "not 2 inline plots in oat.html"
  # Seeds only: no axis to plot against, said so.
  printf 'scenario: waypoint_odometry\nseeds: [1]\n' > seeds.yaml
  "$omnisim" sweep seeds.yaml --out seeds --no-progress > /dev/null
  "$omnisim" merge seeds > merge.txt
  contains merge.txt "wrote 0 plots into seeds/plots"
  "$omnisim" report seeds --out seeds.html > /dev/null
  contains seeds.html "The sweep has no axes: nothing to plot against"
  echo "sweep: 4 plots, byte-stable; worst jobs linked to their pages; the default metrics; bad plots: refused"
  ;;
BadInput)
  make_run run
  echo old > keep.html
  expect_exit 2 "nothere: RUN_DIR|SWEEP_DIR: is not a folder" "$omnisim" report nothere --out keep.html
  mkdir empty
  expect_exit 2 "empty: neither a run folder (truth.csv, estimates.csv, metrics.json" "$omnisim" report empty --out keep.html
  mkdir partial && cp run/truth.csv run/estimates.csv partial/
  expect_exit 2 "partial/metrics.json: missing: a run folder holds truth.csv, estimates.csv, metrics.json" \
    "$omnisim" report partial --out keep.html
  cp -r run corrupt
  "$python" -c "import sys; t = open(sys.argv[1]).read().splitlines(); t[3] = t[3].replace(':', ''); open(sys.argv[1], 'w').write('\n'.join(t))" corrupt/metrics.json
  expect_exit 2 "corrupt/metrics.json:4: not valid JSON" "$omnisim" report corrupt --out keep.html
  cp -r run wrongtype
  sed -i 's/"seed": 1,/"seed": "one",/' wrongtype/metrics.json
  expect_exit 2 "wrongtype/metrics.json: seed: must be a whole number" "$omnisim" report wrongtype --out keep.html
  cp -r run badvalue
  sed -i '0,/"gamallo\.global\.count": [0-9]*/s//"gamallo.global.count": "many"/' badvalue/metrics.json
  expect_exit 2 "badvalue/metrics.json: metrics.gamallo.global.count: must be a number or null" \
    "$omnisim" report badvalue --out keep.html
  cp -r run badcsv
  echo "1,2" >> badcsv/estimates.csv
  expect_exit 2 "badcsv/estimates.csv:$(wc -l < badcsv/estimates.csv): 2 fields, but the header has 7" \
    "$omnisim" report badcsv --out keep.html
  expect_exit 2 "--out: is an existing folder" "$omnisim" report run --out empty
  expect_exit 5 "--out no/such/folder/r.html: cannot write there" "$omnisim" report run --out no/such/folder/r.html
  mkdir locked && chmod 555 locked
  if [[ $(id -u) != 0 ]]; then
    expect_exit 5 "--out locked/r.html: cannot write there" "$omnisim" report run --out locked/r.html
  fi
  expect_exit 2 "unknown option '--bogus'" "$omnisim" report run --out keep.html --bogus
  expect_exit 2 "--out REPORT.html is required" "$omnisim" report run
  # A sweep not merged yet.
  printf 'scenario: waypoint_odometry\nseeds: [1]\n' > s.yaml
  "$omnisim" sweep s.yaml --out sweep --no-progress > /dev/null
  expect_exit 2 "sweep/summary.csv: missing: run \`omnisim merge" "$omnisim" report sweep --out keep.html
  # Nothing half-written: keep.html untouched, no temporary file left anywhere here.
  [[ $(cat keep.html) == old ]] || fail "keep.html was changed"
  [[ -z $(find . -name '.*tmp-*') ]] || { find . -name '.*tmp-*'; fail "a temporary file was left"; }
  echo "bad input: exit 2 or 5 naming the file and the rule, nothing written"
  ;;
MissingMatplotlib)
  make_run run
  mkdir -p fake/matplotlib
  echo 'raise ImportError("No module named matplotlib (this test hides it)")' > fake/matplotlib/__init__.py
  PYTHONPATH=$work/fake expect_exit 4 "the plots need matplotlib for /usr/bin/python3" "$omnisim" report run --out r.html
  contains err.txt "apt-get install python3-matplotlib"
  [[ ! -e r.html ]] || fail "r.html was written"
  OMNISIM_PYTHON=/nonexistent/python3 expect_exit 4 "OMNISIM_PYTHON=/nonexistent/python3 is not an executable file" \
    "$omnisim" report run --out r.html
  printf 'scenario: waypoint_odometry\nseeds: [1]\naxes:\n  duration: [1, 2]\n' > s.yaml
  "$omnisim" sweep s.yaml --out sweep --no-progress > /dev/null
  PYTHONPATH=$work/fake expect_exit 4 "the plots need matplotlib" "$omnisim" merge sweep
  echo "no matplotlib, no Python: exit 4 saying what to install"
  ;;
PaperFigures)
  # The seed papers' figures of docs/results, from the committed CSV files: byte-stable, and a
  # bad CSV refused at its line.
  script=$source_dir/report/omnisim_report.py
  data=$source_dir/docs/results/data
  for i in 1 2; do
    "$python" "$script" gamallo-errors "$data/gamallo_domus_path_images.csv" --out path$i.png --title path > /dev/null
  done
  cmp path1.png path2.png
  "$python" "$script" gamallo-sweep "$data/gamallo_domus_sweep_images.csv" --out sweep.png --title sweep > /dev/null
  [[ -s sweep.png ]] || fail "no sweep.png"
  # Fig. 10(a), the hall's map with the path, from the images CSV and the map JSON: twice the
  # same bytes; a map that is not one refused naming the file.
  for i in 1 2; do
    "$python" "$script" gamallo-path "$data/gamallo_domus_path_images.csv" --map "$data/gamallo_domus_path_map.json" \
      --out map$i.png --title map > /dev/null
  done
  cmp map1.png map2.png
  printf '{"free_space": {"min": [0, 0]}}\n' > badmap.json
  expect_exit 2 "badmap.json: not a map of omnisim-gamallo-figures" \
    "$python" "$script" gamallo-path "$data/gamallo_domus_path_images.csv" --map badmap.json --out bad.png
  [[ ! -e bad.png ]] || fail "bad.png was written"
  # Fig. 7, 8: a frame (a 64 x 48 grey image), a detected light and Map(P), at the image's size.
  "$python" -c "import numpy, matplotlib.image as i; i.imsave('f.png', numpy.full((48, 64), 0.2), cmap='gray')"
  printf '{"image": "f.png", "index": 3, "stamp": 3.5, "horizon": {"centre": [32, 24], "radius": 20, "zenith_deg": 70},\n' > f.json
  printf ' "detected": [[30, 20]], "map_at_estimate": [{"name": "E1", "u": 31, "v": 21}]}\n' >> f.json
  "$python" "$script" gamallo-frame f.json --out frame.png > /dev/null
  "$python" -c "import sys, matplotlib.image as i; a = i.imread(sys.argv[1]); assert a.shape[1] == 850, a.shape" frame.png
  # Sun's frame and panorama (omnisim sun2004-view draws them so; Sun2004Cli.* runs it): two
  # figures at the scale asked for, and detections that are not refused naming the file.
  printf '{"frame": "f.png", "panorama": "f.png", "ring": {"centre": [32, 24], "inner_px": 4, "outer_px": 20},\n' > s_detections.json
  printf ' "blobs": [{"class": "ball", "label": "ball", "box": [60, 10, 70, 20], "omni_outline": [[30, 20], [34, 20], [34, 24]]}]}\n' >> s_detections.json
  "$python" "$script" sun2004-frame s_detections.json --scale 2 > /dev/null
  "$python" -c "import sys, matplotlib.image as i; [sys.exit(1) for f in sys.argv[1:] if i.imread(f).shape[1] != 248]" s_omni.png s_panorama.png ||
    fail "sun2004-frame: not 64 x 2 + 120 px wide"
  rm s_omni.png s_panorama.png
  printf '{"frame": "f.png", "blobs": []}\n' > t_detections.json
  expect_exit 2 "t_detections.json: not the detections of omnisim sun2004-view" \
    "$python" "$script" sun2004-frame s_detections.json t_detections.json
  [[ ! -e s_omni.png && ! -e t_omni.png ]] || fail "a figure was written though one JSON is bad"
  sed -i 's/"f.png"/"missing.png"/' f.json
  expect_exit 2 "missing.png: cannot read the frame" "$python" "$script" gamallo-frame f.json --out bad.png
  [[ ! -e bad.png ]] || fail "bad.png was written"
  printf 'frame,goal_yellow_panorama,goal_yellow_original,goal_blue_panorama,goal_blue_original,ball_panorama,ball_original\n' > k.csv
  printf 'a.png,0.97,0.6,0.96,0.62,0.77,0.6\nb.png,0.96,0.7,,,0.78,0.55\n' >> k.csv
  "$python" "$script" sun2004-k k.csv --out k.png > /dev/null
  "$python" -c "import sys, matplotlib.image as i; a = i.imread(sys.argv[1]); assert a.shape[:2] == (450, 900), a.shape" k.png
  printf 'c.png,0.9,x,0.9,0.6,0.7,0.6\n' >> k.csv
  expect_exit 2 "k.csv:4: goal_yellow_original: must be a number, but it is 'x'" "$python" "$script" sun2004-k k.csv --out bad.png
  [[ ! -e bad.png ]] || fail "bad.png was written"
  echo "paper figures: the same bytes twice, a bad CSV refused at its line"
  ;;
HeadlessChromium)
  check() { "$python" "$source_dir/tests/report/browser_check.py" "$@"; }
  make_run run
  "$omnisim" report run --out run.html > /dev/null
  check run.html --screenshot run.png
  make_sweep sweep "plots: [localization.position_error_m.final]"
  "$omnisim" report sweep --out sweep.html > /dev/null
  check sweep.html --screenshot sweep.png --height 2000
  # The check fails on an image that does not decode and on a console message (one page, both).
  "$python" -c "
t = open('run.html').read()
i = t.index('data:image/png;base64,') + len('data:image/png;base64,')
t = t[:i] + 'AAAA' + t[i + 40:]
open('broken.html', 'w').write(t.replace('</body>', '<script>console.error(\"omnisim test error\")</script></body>'))"
  set +e; check broken.html --screenshot broken.png 2> err.txt; code=$?; set -e
  [[ $code == 1 ]] || { cat err.txt; fail "a broken page passed (exit $code)"; }
  grep -q "1 of 3 images did not decode: trajectory over the map" err.txt || { cat err.txt; fail "a broken image passed"; }
  grep -q 'console: "omnisim test error"' err.txt || { cat err.txt; fail "a console error passed"; }
  echo "headless Chromium: the run and sweep pages clean, screenshots in $work; a broken image and a console error fail"
  ;;
*) fail "unknown case $case_name" ;;
esac
