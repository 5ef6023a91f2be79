# Front end of the CMake build. `make run` runs the demo, `make test` every test.
BUILD      ?= build
BUILD_ASAN ?= build-asan
JOBS       ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_ARGS ?=

.PHONY: all deps configure build run demo-kin identify test test-asan bench bench-pinocchio bench-python bench-topp bench-rt bench-all clean

all: build

deps:
	@scripts/setup-deps.sh

$(BUILD)/build.ninja: | deps
	cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release $(CMAKE_ARGS)

configure: $(BUILD)/build.ninja

build: deps configure
	cmake --build $(BUILD) -j $(JOBS)

# the whole system: ODE plant + executive over CAN, the thesis trajectory with CTC ω = 100
# (RUN_ARGS="--controller pid", "--profile realistic", "--mode CSP", "--realtime", "--program FILE")
RUN_ARGS ?=
run: build
	scripts/run-demo.sh --build $(BUILD) $(RUN_ARGS)

# the core library on its own: reference poses, IK, dynamics cross-checks
demo-kin: build
	$(BUILD)/tools/irb140-kin demo

test: build
	ctest --test-dir $(BUILD) --output-on-failure --no-tests=error -j $(JOBS)

test-asan: deps
	cmake -S . -B $(BUILD_ASAN) -G Ninja -DCMAKE_BUILD_TYPE=Debug -DIRB140_SANITIZE=ON -DIRB140_BUILD_BENCH=OFF $(CMAKE_ARGS)
	cmake --build $(BUILD_ASAN) -j $(JOBS)
	ctest --test-dir $(BUILD_ASAN) --output-on-failure --no-tests=error -j $(JOBS)

# identification on the realistic plant: excitation, logs, irb140-ident, validation, closing the loop
identify: build
	scripts/identify.sh $(BUILD)

bench: build
	@for b in $(BUILD)/bench/bench-*; do echo "== $$b"; $$b || exit 1; done

# the library against Pinocchio (PyPI `pin` in a venv under BUILD_PIN), pinned to CPU 0
BUILD_PIN ?= build-pin
bench-pinocchio: deps
	cmake -S bench/pinocchio -B $(BUILD_PIN) -G Ninja
	cmake --build $(BUILD_PIN) -j $(JOBS)
	taskset -c 0 $(BUILD_PIN)/bench-pinocchio

# the Python package against Pinocchio's Python bindings (CPU 0), then its Dask sweeps (both CPUs)
bench-python: build
	PYTHONPATH=$(BUILD)/python taskset -c 0 $(BUILD)/venv/bin/python bench/bench_python.py --build $(BUILD)
	PYTHONPATH=$(BUILD)/python $(BUILD)/venv/bin/python bench/bench_python.py --build $(BUILD) --sweep-only

# time-optimal parameterisation: the library against toppra, seconds per path (CPU 0)
bench-topp: build
	PYTHONPATH=$(BUILD)/python taskset -c 0 $(BUILD)/venv/bin/python bench/bench_topp.py --build $(BUILD)

# the executive against cyclictest, plant, simulator, gain search, bus load (BENCH_RT_ARGS="-d 60 -k 3")
BENCH_RT_ARGS ?=
bench-rt: build
	scripts/bench-rt.sh -b $(BUILD) $(BENCH_RT_ARGS)

bench-all: bench bench-pinocchio bench-python bench-topp bench-rt

clean:
	rm -rf $(BUILD) $(BUILD_ASAN)
