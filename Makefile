# Swiftlet — the two commands a user needs are `make sim` and `make test`.
PRESET ?= release
BUILD  := build/$(PRESET)
JOBS   ?= 2
MISSION ?= landing
SEED   ?= 1
OUT    ?= out/$(MISSION)

.PHONY: all deps configure build sim test flight-test onboard-aarch64 fuzz check-sanitizers check-sanitizers-ci check-tsan kill-loop overload bench campaign campaign-landing campaign-pampc campaign-dodge campaign-latency campaign-latency-all campaign-fold campaign-tour clean

all: build

deps:
	@bash tools/install-deps.sh

$(BUILD)/CMakeCache.txt:
	cmake --preset $(PRESET)

configure: deps $(BUILD)/CMakeCache.txt

build: configure
	cmake --build $(BUILD) -j$(JOBS)

sim: build
	$(BUILD)/bin/swiftlet sim $(MISSION) --seed $(SEED) --out $(OUT)

test: build
	cd $(BUILD) && ctest --output-on-failure -j$(JOBS)

# The onboard build (SWIFTLET_SIM=OFF): the flight graph and the run/replay/detect/report commands
# without Simbody or the renderer, with the tests that need no simulator (one checks with ldd that
# nothing of Simbody is linked).
flight-test: deps
	cmake --preset flight
	cmake --build build/flight -j$(JOBS)
	cd build/flight && ctest --output-on-failure -j$(JOBS)

# The flight build cross-compiled for aarch64 (Jetson, Snapdragon) by Debian's aarch64-linux-gnu-g++
# against a sysroot of Debian's arm64 packages (tools/install-deps-aarch64.sh, which `make deps`
# does not run): its unit tests, the replay fixtures and the no-Simbody check run under
# qemu-aarch64, then a report of the binary's size and libraries. See the README's "Cross-building
# for a Jetson or Snapdragon (aarch64)". SWIFTLET_AARCH64_SYSROOT: another sysroot (e.g. the board's).
# Real time, run but sensitive to an overloaded host: Px4Link.ReachesOffboard* (a 1 kHz loop
# against node's fake PX4; a 0.5 s stall is a lost link). TEST_TMPDIR keeps the tests' fixed-name
# temporary files apart from other checkouts testing at the same time.
AARCH64_BUILD   := build/flight-aarch64
AARCH64_SYSROOT := $(or $(SWIFTLET_AARCH64_SYSROOT),$(CURDIR)/build/sysroot-aarch64)
AARCH64_CTEST   := TEST_TMPDIR=$(CURDIR)/$(AARCH64_BUILD)/tmp/ nice -n 10 ctest --output-on-failure -j$(JOBS)
onboard-aarch64: export SWIFTLET_AARCH64_SYSROOT := $(SWIFTLET_AARCH64_SYSROOT)
onboard-aarch64: deps
	bash tools/install-deps-aarch64.sh
	nice -n 10 cmake --preset flight-aarch64
	nice -n 10 cmake --build $(AARCH64_BUILD) -j$(JOBS)
	mkdir -p $(AARCH64_BUILD)/tmp
	cd $(AARCH64_BUILD) && $(AARCH64_CTEST) -L '^unit$$'
	cd $(AARCH64_BUILD) && $(AARCH64_CTEST) -R '^(Fixtures/ReplayFixture\..*|flight_build_links_no_simbody)$$'
	bash tools/aarch64-report.sh $(AARCH64_BUILD) $(AARCH64_SYSROOT) | tee $(AARCH64_BUILD)/onboard-aarch64-report.txt

# libFuzzer on the parsers (tests/fuzz; clang, from tools/install-deps-fuzz.sh): FUZZ_SECONDS of
# fuzzing per target, one target at a time (issue 12: ten CPU-minutes each), FUZZ_TARGETS to pick
# some (mavlink mcap events params teraranger arm_link tag_image). Fails on any crash, leak, UB
# report or hang; they land in build/fuzz/artifacts/<target>/.
FUZZ_SECONDS ?= 600
FUZZ_TARGETS ?=
fuzz: deps
	@bash tools/install-deps-fuzz.sh
	cmake --preset fuzz
	cmake --build build/fuzz -j$(JOBS) --target $(if $(FUZZ_TARGETS),$(addprefix fuzz_,$(FUZZ_TARGETS)),fuzz_targets)
	bash tests/fuzz/run_fuzz.sh build/fuzz $(FUZZ_SECONDS) $(FUZZ_TARGETS)

# Sanitizers (issue 12). ASan+UBSan (preset asan-ubsan) over every test: unit, lockstep missions,
# replay — `PRESET=asan-ubsan make test` is the same run. TSan (preset tsan, the flight build's
# core library only) over the tests that run threads: the executive's runtimes, channels,
# wake-ups, the trace writer, the MCAP recorder. Any report fails the run (halt_on_error,
# -fno-sanitize-recover). CI runs check-sanitizers-ci: the core library's tests under both.
TSAN_TESTS := ChannelTest.*:LockstepRuntimeTest.*:RealtimeRuntimeTest.*:WakeupTest.*:Trace.*:TaskTest.*:DelayLine.*:FramePool.*:Mcap*
SAN_ENV    := ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1
check-sanitizers: deps
	cmake --preset asan-ubsan
	cmake --build build/asan-ubsan -j$(JOBS)
	cd build/asan-ubsan && $(SAN_ENV) ctest --output-on-failure -j$(JOBS)
	$(MAKE) --no-print-directory check-tsan
check-sanitizers-ci: deps
	cmake --preset asan-ubsan
	cmake --build build/asan-ubsan -j$(JOBS) --target test_core
	$(SAN_ENV) build/asan-ubsan/tests/test_core --gtest_brief=1
	$(MAKE) --no-print-directory check-tsan
check-tsan:
	cmake --preset tsan
	cmake --build build/tsan -j$(JOBS) --target test_core
	$(SAN_ENV) build/tsan/tests/test_core --gtest_brief=1 --gtest_filter='$(TSAN_TESTS)'

# Reliability runs (issue 12), not CI: 50 SIGKILLs of recording real-time flights, each log read
# back by our reader and @mcap/core (CI runs 5); the event-storm overload ramp against cyclictest.
kill-loop: build
	cd $(BUILD) && SWIFTLET_KILLS=50 tests/test_integration --gtest_filter='RecordReplay.KilledAtRandomMomentsLosesAtMostTheOpenChunk'
overload: build
	python3 tools/overload-ramp.py --binary $(BUILD)/bin/swiftlet --out out/overload

bench: build
	$(BUILD)/tests/swiftlet_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

clean:
	rm -rf build out

# Monte-Carlo sweeps (not CI): 20 seeds at each gap inclination of the acceptance tables, in
# camera mode (issue 06, >= 90 %) and oracle mode (issue 03, >= 95 %).
campaign: build
	python3 tools/campaign.py gap --seeds 20 --binary $(BUILD)/bin/swiftlet --out out/campaign-gap \
	  --vary "gap.roll_deg=0,gap.pitch_deg=0" --vary "gap.roll_deg=20,gap.pitch_deg=0" \
	  --vary "gap.roll_deg=45,gap.pitch_deg=0" --vary "gap.roll_deg=30,gap.pitch_deg=30" \
	  --metrics pos_err_at_gap_m,vel_err_at_gap_mps,min_clearance_m,detection_rate,pose_err_m_mean --min-success 0.90
	python3 tools/campaign.py gap --seeds 20 --binary $(BUILD)/bin/swiftlet --out out/campaign-gap-oracle \
	  --vary "perception.mode=oracle,gap.roll_deg=0,gap.pitch_deg=0" --vary "perception.mode=oracle,gap.roll_deg=20,gap.pitch_deg=0" \
	  --vary "perception.mode=oracle,gap.roll_deg=45,gap.pitch_deg=0" --vary "perception.mode=oracle,gap.roll_deg=30,gap.pitch_deg=30" \
	  --metrics pos_err_at_gap_m,vel_err_at_gap_mps,min_clearance_m --min-success 0.95

# Issue 05's sweep: 20 seeds (each seed also jitters the platform's start and heading) for each
# platform path and speed, without and with a forced 2 s detection gap while tracking.
campaign-landing: build
	python3 tools/campaign.py landing --seeds 20 --binary $(BUILD)/bin/swiftlet --out out/campaign-landing \
	  $(foreach g,0 2,$(foreach p,line circle figure8,$(foreach v,1.2 2.5 4.2,--vary "platform.path=$(p),platform.speed_mps=$(v),fault.detection_gap_s=$(g)"))) \
	  --metrics touchdown_err_m,time_to_land_s,detection_dropout_frac --min-success 0.95

# PAMPC experiments (B.5.2), perception-aware vs baseline.
campaign-pampc: build
	for m in pampc_circle pampc_hover_to_hover pampc_darkness; do \
	  python3 tools/campaign.py $$m --seeds 10 --binary $(BUILD)/bin/swiftlet --out out/campaign-$$m \
	    --vary "mpc.perception_weight=1" --vary "mpc.perception_weight=0" \
	    --metrics poi_visible_frac,poi_center_err_px_rms,pos_err_rms_m,max_pitch_deg,max_climb_m,vio_degraded_frac || exit 1; \
	done

# Issue 08's sweep (App. D): 20 seeds of three balls each, hovering and flying to a goal, at 5, 7
# and 10 m/s with the mono camera, at 10 m/s with the stereo rig; then the baseline without the
# avoidance (success there means nothing hit: it must be low). dodged_frac is the per-throw rate.
DODGE_METRICS := dodged_frac,hits,min_distance_m,detection_latency_ms_mean,detection_pos_err_m_mean,detection_pos_err_m_near,detection_pos_err_m_mid,detection_pos_err_m_far
campaign-dodge: build
	python3 tools/campaign.py dodge --seeds 20 --binary $(BUILD)/bin/swiftlet --out out/campaign-dodge \
	  $(foreach s,hover fly_to_goal,$(foreach v,5 7 10,--vary "dodge.scenario=$(s),throw.speed_mps=$(v)")) \
	  --vary "event_camera.stereo=true,event_detector.obstacle_size_m=0,throw.speed_mps=10" \
	  --metrics $(DODGE_METRICS) --min-success 0.0
	python3 tools/campaign.py dodge --seeds 20 --binary $(BUILD)/bin/swiftlet --out out/campaign-dodge-off \
	  --vary "dodge.enabled=false,throw.speed_mps=7" --vary "dodge.enabled=false,dodge.scenario=fly_to_goal,throw.speed_mps=7" \
	  --metrics $(DODGE_METRICS) --min-success 0.0

# Issue 10's closed-loop validation of App. C: a static pillar, a range oracle, an added latency and
# the bang-bang side-step; for each (s m, tau s, u m/s^2) the speed swept over 0.7-1.3 v_bar, 3 seeds;
# fails if a measured boundary is more than 10 % from the model's v_bar (C.9). u = 5 is outside it
# (the attitude loop overshoots a 27 deg tilt limit: the vehicle is more agile than u), so it is
# reported by `make campaign-latency-all`, not gated. Debian's python3: its python3-matplotlib draws the plot.
LATENCY_COMBOS := 4,0.2,10 6,0.3,10 3,0.1,10 8,0.3,10 5,0.15,7.5 6,0.2,12.5 8,0.4,15
campaign-latency: build
	/usr/bin/python3 tools/latency/validate_latency.py --seeds 3 --binary $(BUILD)/bin/swiftlet --out out/campaign-latency \
	  $(foreach c,$(LATENCY_COMBOS),--combo $(c)) --plot docs/figures/latency_validation.png
campaign-latency-all: build
	/usr/bin/python3 tools/latency/validate_latency.py --seeds 3 --binary $(BUILD)/bin/swiftlet --out out/campaign-latency-all \
	  $(foreach c,$(LATENCY_COMBOS) 4,0.1,5,--combo $(c)) --plot out/campaign-latency-all/latency_validation.png

# Issue 09's hover flights (App. E, Table E.1): 10 seeds of fold_hover, 60 s in each of X, T, H, O
# and a random morphology; fails if a per-axis mean is above Table E.1's or the rate loop overran.
campaign-fold: build
	python3 tools/fold/fold_hover_campaign.py --seeds 10 --binary $(BUILD)/bin/swiftlet --out out/campaign-fold

# Issue 09's tour: 20 seeds of the default tour (circle at 1.2 m/s), 10 each at 2.5 m/s and on a
# figure-eight; fails below 90 % landed. Forced X is the baseline: it must hit the frame every time.
campaign-tour: build
	python3 tools/campaign.py tour --seeds 20 --binary $(BUILD)/bin/swiftlet --out out/campaign-tour --min-success 0.9 \
	  --metrics touchdown_err_m,min_clearance_m,time_to_land_s
	python3 tools/campaign.py tour --seeds 10 --binary $(BUILD)/bin/swiftlet --out out/campaign-tour-variants --min-success 0.9 \
	  --vary platform.speed_mps=2.5 --vary platform.path=figure8 --metrics touchdown_err_m,min_clearance_m,time_to_land_s
