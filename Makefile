# flexgait: the two commands of the README, and a few more.
#   make walk   set up the workspace (if needed) and run the main job: a 30 s walk through the
#               ROS 2 node graph with one gait switch at 15 s, recorded to bags/, with its video
#   make test   set up the workspace (if needed) and run every test (the CI command)
SHELL := /bin/bash
ENV := source ros2_ws/env.sh &&

.PHONY: setup walk test test-slow bench soak clean
setup:
	ros2_ws/setup.sh

walk: setup
	$(ENV) flexgait walk --duration 30 --switch 15 $(SWITCH_CADENCE) $(SWITCH_STEP_LENGTH) --video

# a gait inside the shipped library of this body (docs/GAIT_LIBRARY.md) that no basis point has,
# interpolated as the set says (simplex), where live switches from the self-selected gait walk on
SWITCH_CADENCE ?= 117
SWITCH_STEP_LENGTH ?= 0.80

test: setup
	$(ENV) python -m pytest -q -m "not slow"

test-slow: setup
	$(ENV) python -m pytest -q -m slow

bench: setup
	$(ENV) for b in bench/*.py; do echo "== $$b"; python $$b || exit 1; done

# the soak (not in CI): the graph at real-time pace for SOAK_DURATION simulated seconds, recording,
# a gait switch every 30 s from a seeded schedule; reports RSS, pace, lost messages, falls, the bag
SOAK_DURATION ?= 3600
soak: setup
	$(ENV) python tools/soak.py --duration $(SOAK_DURATION) --out bags/soak

clean:
	rm -rf ros2_ws/build ros2_ws/install ros2_ws/log ros2_ws/.stamps
