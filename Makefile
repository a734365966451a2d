# Swiftlet — the two commands a user needs are `make sim` and `make test`.
PRESET ?= release
BUILD  := build/$(PRESET)
JOBS   ?= 2
MISSION ?= hover
SEED   ?= 1
OUT    ?= out/$(MISSION)

.PHONY: all deps configure build sim test bench clean

all: build

deps:
	@bash tools/install-deps.sh

$(BUILD)/CMakeCache.txt:
	cmake --preset $(PRESET)

configure: deps $(BUILD)/CMakeCache.txt

build: configure
	cmake --build $(BUILD) -j$(JOBS)

sim: build
	$(BUILD)/tasks/swiftlet sim $(MISSION) --seed $(SEED) --out $(OUT)

test: build
	cd $(BUILD) && ctest --output-on-failure -j$(JOBS)

bench: build
	$(BUILD)/tests/swiftlet_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

clean:
	rm -rf build out
