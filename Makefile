# pcdgen: the two quick-start commands (`make demo`, `make test`) and their helpers.
# Every target installs what it needs first (scripts/install-deps.sh is a no-op when done).
BUILD   ?= build
JOBS    ?= 2
CONFIG  ?= Release
WERROR  ?= OFF
DEMO    ?= systems/vertical_coin.yaml
OUT     ?= out

.PHONY: all deps configure build test demo bench clean regenerate update-golden results robustness install format embedded

all: build

deps:
	@bash scripts/install-deps.sh

configure: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=$(CONFIG) -DPCDGEN_WERROR=$(WERROR) > /dev/null

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

test: build
	@ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

# The main job on the default system: the analysis report, then both controllers simulated
# (generated, compiled, run) with their CSV, summary JSON and plot.
demo: build
	@mkdir -p $(OUT)
	@name=$$(basename $(DEMO) .yaml); \
	  $(BUILD)/pcdgen analyze $(DEMO) --json $(OUT)/$$name.json --markdown $(OUT)/$$name.md && \
	  echo "demo: wrote $(OUT)/$$name.md and $(OUT)/$$name.json" && \
	  $(BUILD)/pcdgen design $(DEMO) --fragment $(OUT)/$$name-design.yaml -q && \
	  echo "demo: wrote $(OUT)/$$name-design.yaml (Ipopt design of the switching set)" && \
	  $(BUILD)/pcdgen simulate $(DEMO) --controller pbvc --out $(OUT) --html $(OUT)/$$name-pbvc.html && \
	  $(BUILD)/pcdgen simulate $(DEMO) --controller pbsc --out $(OUT) --html $(OUT)/$$name-pbsc.html

# Timings (Google Benchmark): analysis scaling, and one control+dynamics step against a generic
# dynamic-size baseline in the same run; then generate+compile times. See docs/performance.md.
bench: build
	@cmake --build $(BUILD) -j $(JOBS) --target pcdgen_bench pcdgen_step_bench pcdgen_design_bench pcdgen_formation_bench \
	  pcdgen_controller_latency_bench
	@$(BUILD)/bench/pcdgen_bench --benchmark_counters_tabular=true
	@$(BUILD)/bench/pcdgen_design_bench --benchmark_counters_tabular=true
	@$(BUILD)/bench/pcdgen_step_bench --benchmark_counters_tabular=true
	@$(BUILD)/bench/pcdgen_formation_bench --benchmark_counters_tabular=true \
	  --benchmark_out=$(BUILD)/formation_bench.json --benchmark_out_format=json
	@python3 bench/plot_formation_bench.py $(BUILD)/formation_bench.json $(BUILD)/formation-cost-per-robot.png
	@$(BUILD)/bench/pcdgen_controller_latency_bench
	@bash bench/generate_compile_bench.sh $(BUILD)/pcdgen

# The Monte Carlo robustness study of docs/robustness.md: the default grid (PBVC, PBSC, adaptive
# PBVC, robust PBSC and the baseline × inertia errors 0-50 %) on the coin, the hopping robot and the
# formation, on Dask over all cores, into docs/results/robustness/. 200 runs per cell: 13 000 runs
# (the hopping robot has no Sec. IV-D controllers), 10-12 min measured on 2 cores that other jobs
# shared (docs/robustness.md, "Results").
ROBUSTNESS_RUNS ?= 200
ROBUSTNESS_OUT  ?= docs/results/robustness
robustness: build
	@$(BUILD)/pcdgen robustness systems/vertical_coin.yaml systems/hopping_robot.yaml systems/wmr_formation4.yaml \
	  --runs $(ROBUSTNESS_RUNS) --out $(ROBUSTNESS_OUT)

# The generated controllers of two committed systems cross-compiled for a Cortex-M7 (bare metal,
# newlib, no heap, on QEMU's mps2-an500) and aarch64 Linux (static, qemu-aarch64), replaying a host
# closed loop: one JSON line per target, system and controller (docs/embedded.md). It needs no
# build of pcdgen: the inputs are generated/'s committed headers and the header-only runtime.
embedded:
	@bash scripts/install-embedded-deps.sh
	@python3 tests/embedded/run_embedded.py --out $(BUILD)/embedded

# Installs the generator, runtime headers, templates and the CMake package (find_package(pcdgen)).
PREFIX ?= /usr/local
install: build
	@cmake --install $(BUILD) --prefix $(PREFIX)

clean:
	@rm -rf $(BUILD) $(OUT)

regenerate: build
	@cmake --build $(BUILD) --target regenerate

# tests/emit/golden and tests/report/golden rewritten from the current generator, after an
# intended change of the emitted code or the reports (docs/testing.md, "Golden files").
update-golden: configure
	@cmake --build $(BUILD) -j $(JOBS) --target update_golden

# Sec. V reproduced: simulations, Monte Carlo, plots and the table of docs/results.md.
results: build
	@bash scripts/results.sh $(BUILD)/pcdgen

# Formats the C++ sources we write (not emitted code) with .clang-format; .ci/run checks it.
format: deps
	@bash scripts/check_format.sh --fix
