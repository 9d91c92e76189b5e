# The walker suite's entry points (see README.md):
#   make demo          install the Debian packages, build, run the main job
#   make test          install the Debian packages, build, run every check and test
#   make bench         build and run every benchmark executable (*_bench*), and the long documented commands
#   make install       build, then install into PREFIX (default build/install)
#   make format        clang-format every C++ file;  make format-check  only check
# Each step is skipped when its inputs did not change, so re-running is fast.
#
# Variables: BUILD_DIR (build), JOBS (2), CMAKE_ARGS (extra cmake arguments), PREFIX (where
# make install installs: build/install),
# SKIP_PACKAGES (catkin packages not to build, e.g. SKIP_PACKAGES="walker_driver walker_sim").

SHELL := /bin/bash
MAKEFLAGS += --no-print-directory
.DEFAULT_GOAL := demo

BUILD_DIR ?= build
JOBS ?= 2
CMAKE_ARGS ?=
SKIP_PACKAGES ?=
empty :=
space := $(empty) $(empty)
CATKIN_BLACKLIST := $(subst $(space),;,$(strip $(subst ;, ,$(SKIP_PACKAGES))))
SYSTEM_PYTHON := /usr/bin/python3
PACKAGE_LIST := debian-packages.txt

# Debian's ROS scripts start with `#!/usr/bin/env python3`: when python3 on PATH is another
# interpreter (pyenv, a venv), put one that is Debian's first.
PYTHON_SHIM := $(CURDIR)/$(BUILD_DIR)/system-python
export PATH := $(PYTHON_SHIM):$(PATH)

CONFIGURED := $(BUILD_DIR)/.configured
INPUTS := $(BUILD_DIR)/.configure-inputs
DEVEL_SETUP := $(BUILD_DIR)/devel/setup.bash

.PHONY: demo test bench install format format-check deps configure build clean help FORCE

help:
	@sed -n 's/^#   //p' $(firstword $(MAKEFILE_LIST))

# ---------------------------------------------------------------- main jobs
# The main job: the walker walks (walker_sim.launch: the uniform model at k = 6 from a start in
# its gait's basin; master and nodes on loopback). With a display: in rviz, in real time, until
# Ctrl-C. Without one: 20 s of the gait in lockstep (paced to real time, as recording asks),
# recorded to a bag, then the bag's gait report and plots.
DEMO_DIR := $(CURDIR)/$(BUILD_DIR)/demo
demo: build
	@set -e; source $(DEVEL_SETUP); \
	if [ -n "$$DISPLAY" ]; then \
	  echo "== rosrun walker_sim walker_demo: the walker in rviz (Ctrl-C to stop)"; \
	  rosrun walker_sim walker_demo; \
	else \
	  mkdir -p $(DEMO_DIR); rm -f $(DEMO_DIR)/walker_demo.bag; \
	  echo "== no display (\$$DISPLAY is not set): 20 s of the walk in lockstep, recorded to $(DEMO_DIR)/walker_demo.bag"; \
	  rosrun walker_sim walker_demo mode:=lockstep duration:=20 record:=true rviz:=false \
	    bag:=$(DEMO_DIR)/walker_demo.bag > $(DEMO_DIR)/roslaunch.log 2>&1 \
	    || { tail -n 30 $(DEMO_DIR)/roslaunch.log; exit 1; }; \
	  grep -h "walker_sim: duration" $(DEMO_DIR)/roslaunch.log | sed 's/.*walker_sim: /  /; s/\x1b\[[0-9;]*m//g'; \
	  echo "== walker_bag_report $(DEMO_DIR)/walker_demo.bag"; \
	  rosrun walker_analysis walker_bag_report $(DEMO_DIR)/walker_demo.bag --out $(DEMO_DIR); \
	  echo; \
	  echo "Plots (joint angles, the theta3 phase plane, hip torque, a stick figure): $(DEMO_DIR)/*.png"; \
	  echo "To watch the walker: on a desktop (or ssh -X) run make demo again, or"; \
	  echo "  source $(DEVEL_SETUP) && rosrun walker_sim walker_demo"; \
	fi

# A failed set-up or build still ends with the summary line.
test:
	@$(MAKE) build || { echo "make test: set-up or build failed, no test ran"; echo "0 passed, 1 failed"; exit 1; }
	@BUILD_DIR=$(BUILD_DIR) JOBS=$(JOBS) SKIP_PACKAGES="$(CATKIN_BLACKLIST)" tools/run-tests.sh

bench: build
	@set -e; source $(DEVEL_SETUP); found=0; \
	for exe in $$(find $(BUILD_DIR)/devel/lib/*/ -maxdepth 1 -type f -name '*_bench*' -perm -u+x 2>/dev/null | sort); do \
	  found=1; echo "== $$exe"; "$$exe"; \
	done; \
	if [ $$found -eq 0 ]; then echo "bench: no benchmark executables (*_bench*) in $(BUILD_DIR)/devel/lib/*/"; fi; \
	echo "== the documented commands marked long (docs/doc-commands.yaml)"; \
	ROS_HOME=$$(mktemp -d) ROS_LOG_DIR=$$(mktemp -d) ROS_IP=127.0.0.1 $(SYSTEM_PYTHON) tools/check-doc-commands.py --long-only

# The install space, as `catkin_make install` makes it: setup.bash, bin/lib/share/include, no
# path into the source tree or build/. The prefix is a cmake setting (catkin writes it into
# setup.sh, the .pc and Config.cmake files), so a new PREFIX reconfigures build/ (nothing is
# recompiled). The workspace's own devel space is dropped from CMAKE_PREFIX_PATH for that, or
# the install space would extend it.
PREFIX ?= $(BUILD_DIR)/install
INSTALL_PREFIX = $(abspath $(PREFIX))
install: build
	@set -eo pipefail; \
	configured=$$(sed -n 's/^CMAKE_INSTALL_PREFIX:PATH=//p' $(BUILD_DIR)/CMakeCache.txt); \
	if [[ $$configured != "$(INSTALL_PREFIX)" ]]; then \
	  echo "== configuring $(BUILD_DIR) to install into $(INSTALL_PREFIX)"; \
	  prefixes=$$(tr : '\n' <<<"$${CMAKE_PREFIX_PATH:-}" | grep -vx "$(abspath $(BUILD_DIR))/devel/\?" | paste -sd: || true); \
	  CMAKE_PREFIX_PATH=$$prefixes cmake -S . -B $(BUILD_DIR) "-DCMAKE_INSTALL_PREFIX=$(INSTALL_PREFIX)" >/dev/null; \
	fi; \
	echo "== installing into $(INSTALL_PREFIX)"; \
	cmake --build $(BUILD_DIR) --target install -- -j$(JOBS) | { grep -v '^-- \(Installing\|Up-to-date\|Set runtime path\)' || true; }; \
	echo "Installed: source $(INSTALL_PREFIX)/setup.bash"

format:
	@tools/format.sh

format-check:
	@tools/format.sh --check

# ---------------------------------------------------------------- set-up steps
deps:
	@tools/install-deps.sh $(PACKAGE_LIST)

$(PYTHON_SHIM)/python3:
	@mkdir -p $(PYTHON_SHIM)
	@ln -sf $(SYSTEM_PYTHON) $@

# What configuring depends on besides CMakeLists.txt: the set of packages, CMAKE_ARGS and
# SKIP_PACKAGES.
# The file is rewritten only when that changes, so cmake reruns only then.
$(INPUTS): FORCE
	@mkdir -p $(BUILD_DIR)
	@{ find . \( -path ./$(BUILD_DIR) -o -path ./.git \) -prune -o -name package.xml -print | sort; \
	   echo 'CMAKE_ARGS=$(CMAKE_ARGS)'; echo 'SKIP_PACKAGES=$(CATKIN_BLACKLIST)'; } > $@.new
	@if cmp -s $@.new $@; then rm $@.new; else mv $@.new $@; fi

$(CONFIGURED): CMakeLists.txt $(INPUTS) | deps $(PYTHON_SHIM)/python3
	cmake -S . -B $(BUILD_DIR) -DPYTHON_EXECUTABLE=$(SYSTEM_PYTHON) -DCMAKE_BUILD_TYPE=Release \
	  "-DCATKIN_BLACKLIST_PACKAGES=$(CATKIN_BLACKLIST)" $(CMAKE_ARGS)
	@touch $@

configure: $(CONFIGURED)

build: $(CONFIGURED)
	cmake --build $(BUILD_DIR) -- -j$(JOBS)

clean:
	rm -rf $(BUILD_DIR)

FORCE:
