# thicket: the two commands of the README, and a few more.
#   make run    install what is missing, build, run the main job on its defaults
#   make test   install what is missing, build, run the whole test suite
#   make bench  build and run the benchmarks (Google Benchmark, JSON in build/bench/)
#   make fuzz SECONDS=N   libFuzzer on every loader under ASan and UBSan (clang-14), N s each
#   make fuzz SECONDS=N RUNS=M HARNESS="plan pfm"   at most M executions each, some harnesses
#   make test SANITIZE=address,undefined   core, world and perception tests under sanitizers
#     (own build folder; SANITIZE_MODULES="core odometry" or all for others)
SANITIZE ?=
ifneq ($(SANITIZE),)
BUILD ?= build-sanitize
else
BUILD ?= build
endif
BUILD_TYPE ?= Release
WERROR ?= OFF
JOBS ?= 2
THICKET_DATA_DIR ?= $(abspath ../shared/data)
OUT ?= out
# The camera profile of the model's images (render.camera.profile): realistic, the default.
PROFILE ?= realistic
ifeq ($(PROFILE),realistic)
MODEL ?= $(OUT)/model/depth.yml
MODEL_DATA ?= $(OUT)/model/data
else
MODEL ?= $(OUT)/model/depth_$(PROFILE).yml
MODEL_DATA ?= $(OUT)/model/data_$(PROFILE)
endif

.PHONY: deps configure build build-app model run test bench fuzz clean

# `make test` also installs Slurm, GNU parallel and ROS 1 (before configuring, so that ros/
# is built); `make run` needs none of them.
DEPS_FLAGS ?=
test: DEPS_FLAGS = --cluster --ros

deps:
	@scripts/install-deps.sh $(DEPS_FLAGS)

configure: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) -DTHICKET_WERROR=$(WERROR) \
	  -DTHICKET_DATA_DIR=$(THICKET_DATA_DIR) -DTHICKET_SANITIZE=$(SANITIZE) >/dev/null

build: configure
	@cmake --build $(BUILD) -j$(JOBS)

build-app: configure
	@cmake --build $(BUILD) -j$(JOBS) --target thicket

# The depth model the main job flies with: 1500 frame pairs of seeded training flights
# (generated forests, both clutter levels, four illuminations) seen by the realistic camera
# (PROFILE=clean for the clean world's model, out/model/depth_clean.yml), CLS on the budgeted
# prefix of the feature selection (docs/results.md, "Budgeted feature selection": the OMP
# order hog, laws, structure_tensor, radon, tree reaches the held-out error of all six groups
# in a quarter of their time; flow, three quarters of it, buys nothing). MODEL_GROUPS=all for
# every group. A model of other groups or another profile (MODEL.groups says which) is trained
# again; the data set caches only MODEL_GROUPS (MODEL_DATA.groups says which).
MODEL_GROUPS ?= hog,laws,structure_tensor,radon,tree
MODEL_STAMP = $(MODEL_GROUPS) $(PROFILE)
model: build-app
	@if [ ! -f $(MODEL) ] || [ "$$(cat $(MODEL).groups 2>/dev/null)" != "$(MODEL_STAMP)" ]; then \
	  echo "make: no depth model of $(MODEL_STAMP) at $(MODEL): training one (a few minutes)"; \
	  if [ ! -f $(MODEL_DATA)/manifest.json ] || \
	      [ "$$(cat $(MODEL_DATA).groups 2>/dev/null)" != "$(MODEL_STAMP)" ]; then \
	    rm -rf $(MODEL_DATA) $(MODEL_DATA).groups; \
	    $(BUILD)/apps/thicket --seed 101 --set render.camera.profile=$(PROFILE) dataset generate \
	      --frames 1500 --groups $(MODEL_GROUPS) --out $(MODEL_DATA) && \
	      echo "$(MODEL_STAMP)" > $(MODEL_DATA).groups || exit 1; \
	  fi; \
	  $(BUILD)/apps/thicket depth train --data $(MODEL_DATA) --regressor cls \
	    --groups $(MODEL_GROUPS) --out $(MODEL) && echo "$(MODEL_STAMP)" > $(MODEL).groups; \
	fi

# The main job: the whole system (quadrotor, monocular depth with multiple predictions,
# downward-camera odometry) through a generated forest at the paper's high clutter, on every
# core (FLY_THREADS=1 for one: the same flight, byte for byte, more slowly).
FLY_THREADS ?= $(shell n=$$(nproc 2>/dev/null || echo 1); [ $$n -gt 64 ] && n=64; echo $$n)
run: model
	$(BUILD)/apps/thicket --seed 1 --set render.camera.profile=$(PROFILE) fly --scenario whole-system \
	  --model $(MODEL) --threads $(FLY_THREADS) --out $(OUT)/whole-system

# With SANITIZE, the unit tests of SANITIZE_MODULES (the modules that read files) in their own
# build folder; SANITIZE_MODULES=all builds and runs the whole suite. Slurm and GNU parallel
# for the tests of experiments in shards (skipped without them).
SANITIZE_MODULES ?= core world perception
ifeq ($(SANITIZE),)
test: build
	@cd $(BUILD) && ctest --output-on-failure -j$(JOBS)
else ifeq ($(SANITIZE_MODULES),all)
test: build
	@cd $(BUILD) && ctest --output-on-failure -j$(JOBS)
else
test: configure
	@cmake --build $(BUILD) -j$(JOBS) --target $(addsuffix _tests,$(SANITIZE_MODULES))
	@set -e; for m in $(SANITIZE_MODULES); do echo "== $$m (sanitizers: $(SANITIZE))"; \
	  $(BUILD)/tests/$${m}_tests --gtest_brief=1; done
endif

bench: build
	@cmake --build $(BUILD) -j$(JOBS) --target thicket-bench
	$(BUILD)/bench/thicket-bench --benchmark_min_time=2 --benchmark_out=$(BUILD)/bench/results.json --benchmark_out_format=json

# The fuzzers: a build folder of their own (clang, libFuzzer, ASan, UBSan); each harness runs
# SECONDS on its corpus, and what crashes, hangs or runs out of memory lands in
# fuzz/regressions/<harness>/, which `make test` replays.
SECONDS ?= 60
RUNS ?=
HARNESS ?=
FUZZ_BUILD ?= build-fuzz
fuzz:
	@scripts/install-deps.sh --fuzz
	@cmake -S . -B $(FUZZ_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++-14 \
	  -DTHICKET_FUZZ=ON -DTHICKET_SANITIZE=address,undefined -DTHICKET_BUILD_TESTS=OFF \
	  -DTHICKET_BUILD_BENCH=OFF -DTHICKET_DATA_DIR=$(THICKET_DATA_DIR) >/dev/null
	@cmake --build $(FUZZ_BUILD) -j$(JOBS) --target fuzzers
	@RUNS=$(RUNS) scripts/fuzz.sh $(FUZZ_BUILD) $(SECONDS) $(HARNESS)

clean:
	rm -rf $(BUILD)
