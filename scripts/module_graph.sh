#!/usr/bin/env bash
# Draws the module graph of docs/architecture.md from the build's own link lines:
#   scripts/module_graph.sh            # writes docs/images/module_graph.{dot,png}
# cmake --graphviz on the configured build tree, with the libraries and the omnisim program
# only (no tests, benchmarks, tools or external libraries); solid arrows are public links,
# dotted ones private.
set -euo pipefail
cd "$(dirname "$0")/.."
command -v dot >/dev/null || { echo "module_graph.sh: needs graphviz (apt-get install graphviz)" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/build"
# cmake reads the options from the build folder.
cat > "$work/build/CMakeGraphVizOptions.cmake" <<'OPTIONS'
set(GRAPHVIZ_GRAPH_NAME "omnisim")
set(GRAPHVIZ_EXECUTABLES TRUE)
set(GRAPHVIZ_STATIC_LIBS TRUE)
set(GRAPHVIZ_SHARED_LIBS TRUE)
set(GRAPHVIZ_EXTERNAL_LIBS FALSE)
set(GRAPHVIZ_GENERATE_PER_TARGET FALSE)
set(GRAPHVIZ_GENERATE_DEPENDERS FALSE)
set(GRAPHVIZ_IGNORE_TARGETS "_test$;^test_support$;^omnisim-;^bench_scene$;^GTest::;^benchmark::;^gtest;^gmock")
OPTIONS
cmake -S . -B "$work/build" -DOMNISIM_BUILD_TESTS=OFF -DOMNISIM_BUILD_BENCHMARKS=OFF >/dev/null
(cd "$work" && cmake --graphviz="$work/graph.dot" "$work/build" >/dev/null)
mkdir -p docs/images
# cmake's own nodes and edges, the program on top and optics at the bottom; cmake's legend of
# target kinds is replaced by one of the arrows (every node here is a static library but the
# program).
python3 - "$work/graph.dot" docs/images/module_graph.dot <<'PY'
import re, sys
dot = open(sys.argv[1]).read()
dot = re.sub(r'subgraph clusterLegend \{.*?\n\}\n', '', dot, flags=re.S)
dot = dot.replace('digraph "omnisim" {', 'digraph "omnisim" {\n  rankdir = "BT";\n  label = "solid: public link   dotted: private link";\n  labelloc = "b";', 1)
open(sys.argv[2], 'w').write(dot)
PY
dot -Tpng -Gdpi=110 docs/images/module_graph.dot -o docs/images/module_graph.png
echo "wrote docs/images/module_graph.dot and docs/images/module_graph.png"
