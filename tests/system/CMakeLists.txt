# The running system. Unit tests (label unit) check the controller's loop logic, the simulator's
# kinematics and the messages in-process, without the network; end-to-end tests (label system) start
# the real processes over real LCM, each on its own multicast port.
esm_add_test(test_system_units
  SOURCES controller_core_test.cpp latest_value_test.cpp messages_test.cpp camera_kinematics_test.cpp
  LIBS esm_controller_loop esm_sim esm_cli Threads::Threads
  LABELS unit)
# Its own binary: it replaces the global operator new to count allocations.
esm_add_test(test_controller_allocation
  SOURCES controller_allocation_test.cpp
  LIBS esm_controller_loop
  LABELS unit)
