# thicket: the two commands of the README, and a few more.
#   make run    install what is missing, build, run the main job on its defaults
#   make test   install what is missing, build, run the whole test suite
#   make bench  build and run the benchmarks (Google Benchmark, JSON in build/bench/)
BUILD ?= build
BUILD_TYPE ?= Release
WERROR ?= OFF
JOBS ?= 2
THICKET_DATA_DIR ?= $(abspath ../shared/data)
OUT ?= out

.PHONY: deps configure build run test bench clean

deps:
	@scripts/install-deps.sh

configure: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) -DTHICKET_WERROR=$(WERROR) \
	  -DTHICKET_DATA_DIR=$(THICKET_DATA_DIR) >/dev/null

build: configure
	@cmake --build $(BUILD) -j$(JOBS)

run: build
	$(BUILD)/apps/thicket demo --out $(OUT)/demo

test: build
	@cd $(BUILD) && ctest --output-on-failure -j$(JOBS)

bench: build
	@cmake --build $(BUILD) -j$(JOBS) --target thicket-bench
	$(BUILD)/bench/thicket-bench --benchmark_min_time=2 --benchmark_out=$(BUILD)/bench/results.json --benchmark_out_format=json

clean:
	rm -rf $(BUILD)
