graindem_test(jobs_tests SOURCES test_scene_from_proto.cc LIBS graindem_jobs)
# Laboratory specs → engine options (accuracy presets), one small real shear-test job, and the
# `graindem submit` lab flags (client/lab_submit.cc, compiled in: the CLI is an executable).
graindem_test(lab_jobs_tests
  SOURCES
    test_lab_job_from_proto.cc
    test_lab_submit.cc
    ${PROJECT_SOURCE_DIR}/client/lab_submit.cc
  LIBS graindem_jobs CLI11::CLI11)
