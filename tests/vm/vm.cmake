# The whole loop over real kernel SocketCAN in a VM (docs/reliability.md, "SocketCAN in a
# VM"): Debian's kernel and CAN modules in qemu-system-x86_64 -accel tcg with an initramfs the
# test builds; the CiA 301/402 network of models/irb140-bus.yaml on vcan0-2 (plant drives,
# irb140-rt master, lockstep), the candump log checked against the bus file and its DBC
# (tests/vm/check_candump.py). 3.5-4 min. Skips (77) only without qemu or the kernel
# package. LCM inside the VM: 8200.
if(NOT IRB140_BUILD_TESTS)
  return()
endif()
add_test(NAME vm_socketcan
  COMMAND ${PROJECT_SOURCE_DIR}/tests/vm/run-vm-test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(vm_socketcan PROPERTIES RUN_SERIAL TRUE TIMEOUT 900 SKIP_RETURN_CODE 77 LABELS vm)
