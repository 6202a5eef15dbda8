# PREC node suite. The two commands that matter: `make demo` and `make test`.
SHELL := /bin/bash
BUILD ?= build
DEVEL ?= devel
JOBS  ?= 2
# Debian's ROS tools need the system python, not the pyenv one first on PATH.
ROS_ENV = export PATH=/usr/bin:/bin:$$PATH ROS_HOME=$(CURDIR)/.ros_home ROS_LOG_DIR=$(CURDIR)/.ros_home/log ROS_HOSTNAME=localhost PYTHONNOUSERSITE=1;
SOURCE  = $(ROS_ENV) source $(CURDIR)/$(DEVEL)/setup.bash;
CATKIN  = catkin_make --source $(CURDIR) --build $(CURDIR)/$(BUILD) -DCATKIN_DEVEL_PREFIX=$(CURDIR)/$(DEVEL) -DCMAKE_BUILD_TYPE=Release

.PHONY: deps build test unit demo bench clean format

deps:
	@bash scripts/install-deps

build: deps
	@mkdir -p $(DEVEL)/lib/python3/dist-packages .ros_home/log
	$(ROS_ENV) $(CATKIN) -j$(JOBS)

# Builds everything, runs every gtest and rostest, prints the verdict.
test: build
	@rm -rf $(BUILD)/test_results
	$(ROS_ENV) source $(DEVEL)/setup.bash; $(CATKIN) -j$(JOBS) tests
	@# run_tests has no per-test timeout: bound the whole run so a hang fails fast, not at CI's limit.
	-$(ROS_ENV) source $(DEVEL)/setup.bash; timeout 1800 $(CATKIN) -j1 run_tests; \
	  if [ $$? -eq 124 ]; then echo "make test: run_tests timed out after 1800 s (a hung test)"; touch $(BUILD)/test_results/TIMED_OUT; fi
	@$(ROS_ENV) bash scripts/test-summary $(BUILD)/test_results

demo: build
	@$(SOURCE) bash scripts/demo

bench: build
	@$(SOURCE) bash scripts/bench

format:
	@find src prec_* -name '*.cpp' -o -name '*.h' | xargs clang-format -i

clean:
	rm -rf $(BUILD) $(DEVEL)
