# Deployment and operations: the HTTP operations endpoint, health probe and config file against
# a real graindemd; the Dockerfile, systemd unit and Kubernetes manifests checked offline.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB_TEST REQUIRED IMPORTED_TARGET cpp-httplib)
graindem_test(ops_e2e_tests SOURCES test_ops_e2e.cc ${PROJECT_SOURCE_DIR}/tests/e2e/server_process.cc
  LIBS graindem_proto graindem_service_test_support gRPC::grpc++ PkgConfig::HTTPLIB_TEST)
add_dependencies(ops_e2e_tests graindem graindemd graindem-health)

# Debian's python3 (python3-yaml, python3-jsonschema from deploy/install-deps.sh).
find_program(GRAINDEM_DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
add_test(NAME Deploy.DockerfilePackages
  COMMAND ${GRAINDEM_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_dockerfile.py
    ${PROJECT_SOURCE_DIR}/deploy/Dockerfile ${PROJECT_SOURCE_DIR}/deploy/install-deps.sh
    $<TARGET_FILE:graindemd> $<TARGET_FILE:graindem> $<TARGET_FILE:graindem-health>)
add_test(NAME Deploy.SystemdUnit
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_systemd.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
add_test(NAME Deploy.KubernetesManifests
  COMMAND ${GRAINDEM_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_k8s.py
    ${CMAKE_CURRENT_SOURCE_DIR}/k8s_schema.json ${PROJECT_SOURCE_DIR}/deploy/k8s/graindemd.yaml
    ${PROJECT_SOURCE_DIR}/deploy/k8s/campaign-indexed-job.yaml)
