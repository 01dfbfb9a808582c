# SPDX-License-Identifier: BSD-2-Clause
# The builds of .ci/build.sh (firmware, host) and of .ci/test.sh (also the
# host without Ipopt and the two fuzz targets) as one make, so that they share
# its job slots (-j): GNU make's jobserver reaches the CMake trees' own makes
# through $(MAKE) (the trees are configured with CMake's default generator,
# Unix Makefiles). One make instead of one build after the other: no core
# waits for the last file of one tree while the next tree is still to start.
#   make -f .ci/builds.mk -j2 firmware host [noipopt fuzz_qp fuzz_sqp]
.PHONY: firmware firmware-stm32f405 host noipopt fuzz_qp fuzz_sqp
firmware:
	+$(MAKE) -C build/firmware
firmware-stm32f405:
	+$(MAKE) -C build/firmware-stm32f405
host:
	+$(MAKE) -C build/host
# The CLI and the peer-free host tests only (.ci/test.sh says why).
noipopt:
	+$(MAKE) -C build/host-noipopt sailopt_cli sailopt_host_tests
# One job each (one clang each); the log is printed if the build fails.
fuzz_qp fuzz_sqp:
	@mkdir -p build
	@tests/fuzz/run.sh --build $(@:fuzz_%=%) >build/$@-build.log 2>&1 || { cat build/$@-build.log; exit 1; }
