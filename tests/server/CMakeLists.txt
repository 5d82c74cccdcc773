# Service tests: the job runner, the job store and the services in-process, plus the helpers
# the end-to-end tests share (a small scene, result-file comparison).
add_library(graindem_service_test_support STATIC sphere_drop_scene.cc hdf5_compare.cc)
target_link_libraries(graindem_service_test_support PUBLIC HDF5::HDF5 PRIVATE graindem_warnings)

graindem_test(server_runner_tests SOURCES test_scene_job_runner.cc test_lab_job_runner.cc
  LIBS graindem_jobs graindem_service_test_support)

# A seeded random mutator of valid job specs against the real validation path, for a bounded
# time (GRAINDEM_FUZZ_SECONDS, 20 s here): no crash, every refusal names a field.
graindem_test(validation_fuzz_tests SOURCES test_validation_fuzz.cc
  LIBS graindem_service_common graindem_jobs graindem_service_test_support)

# The server's parts on their own, in-process and fast: the job store, ListJobs page tokens,
# bearer-token auth, job validation and the template catalog.
graindem_test(server_unit_tests
  SOURCES
    test_job_store.cc
    test_page_token.cc
    test_auth.cc
    test_job_validation.cc
    test_template_catalog.cc
  LIBS graindem_server graindem_service_test_support)
