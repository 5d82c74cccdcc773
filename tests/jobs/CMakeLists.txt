graindem_test(jobs_tests SOURCES test_scene_from_proto.cc LIBS graindem_jobs)
