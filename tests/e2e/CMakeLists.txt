# End-to-end tests: a real graindemd process on loopback and the real graindem client.
graindem_test(e2e_tests SOURCES test_service_e2e.cc test_templates_e2e.cc server_process.cc
  LIBS graindem_proto graindem_service_test_support graindem_engine graindem_shape gRPC::grpc++)
add_dependencies(e2e_tests graindem graindemd)

# `graindem templates list | get | create | delete` against a real graindemd.
graindem_test(templates_cli_e2e_tests SOURCES test_templates_cli_e2e.cc server_process.cc
  LIBS graindem_proto graindem_service_test_support graindem_engine gRPC::grpc++)
add_dependencies(templates_cli_e2e_tests graindem graindemd)

# Requests that used to crash, stall or mislead graindemd, against a real server process.
graindem_test(hostile_input_e2e_tests SOURCES test_hostile_input_e2e.cc server_process.cc
  LIBS graindem_proto graindem_service_test_support graindem_engine gRPC::grpc++)
add_dependencies(hostile_input_e2e_tests graindem graindemd)

# Faults against a real graindemd: a full disk (tmpfs in a private mount namespace, skipped where
# mounting is not allowed), readiness, restarts and kill -9, the secure defaults.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB_FAULTS REQUIRED IMPORTED_TARGET cpp-httplib)
graindem_test(faults_e2e_tests SOURCES test_faults_e2e.cc server_process.cc
  LIBS graindem_proto graindem_service_test_support graindem_engine gRPC::grpc++
       PkgConfig::HTTPLIB_FAULTS)
add_dependencies(faults_e2e_tests graindem graindemd graindem-health)
