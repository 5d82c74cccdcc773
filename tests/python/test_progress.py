"""graindem.progress prints what `graindem watch` prints: the same strings as
tests/jobs/test_lab_submit.cc (LabProgressLines) asserts for the C++ client."""

from graindem import duration_text, jobs_pb2, lab_progress_text, progress_text


def progress_job():
    job = jobs_pb2.Job(name="jobs/x", kind=jobs_pb2.JOB_KIND_CAMPAIGN, state=jobs_pb2.RUNNING)
    p = job.progress
    p.fraction, p.test_index, p.test_count = 0.124, 2, 4
    p.target_stress_pa, p.void_ratio = 50e3, 0.61234
    p.job_step, p.job_total_steps, p.time_steps_per_second, p.eta_s = 61500, 497000, 610.4, 714.2
    return job


def test_approach_servo_and_shear_lines_match_the_cli():
    job = progress_job()
    p = job.progress
    p.stage, p.phase = "consolidation", "approach"
    p.normal_stress_pa, p.height_m, p.expected_height_m = 1234.5, 0.0413, 0.01804
    assert progress_text(job) == (
        "jobs/x RUNNING  12.4 %  test 2/4 consolidation, walls closing: sigma_v 1.234 of "
        "50.000 kPa  height 41.30 mm (stops near 18.0 mm)  e 0.6123  step 61500 of ~497000 "
        "(610 steps/s)  ETA 11 min 54 s")
    p.phase, p.normal_stress_pa = "servo", 48100.0
    assert lab_progress_text(job) == (
        "test 2/4 consolidation, servo to equilibrium: sigma_v 48.100 of 50.000 kPa  first "
        "equilibrium check pending  e 0.6123")
    q = p.equilibrium
    q.checks, q.checks_passed, q.checks_required = 2, 1, 3
    q.stress_pa, q.stress_tolerance = 49612.0, 0.01
    q.unbalanced_force_ratio, q.max_unbalanced_force_ratio = 4.23e-3, 0.01
    q.kinetic_energy_ratio, q.max_kinetic_energy_ratio = 3.04e-5, 1e-4
    assert lab_progress_text(job) == (
        "test 2/4 consolidation, servo to equilibrium: sigma_v 49.612 of 50.000 kPa (within "
        "1 %)  UFR 4.2e-03 (<= 1e-02)  Ek/Ec 3.0e-05 (<= 1e-04)  checks passed 1/3 in a row  "
        "e 0.6123")
    p.stage, p.shear_ratio, p.shear_stress_pa, p.normal_stress_pa = "shear", 0.0942, 31880.0, 50210.0
    assert lab_progress_text(job) == (
        "test 2/4 shear 9.42 %  tau 31.880 kPa  sigma_n 50.210 of 50.000 kPa  e 0.6123")
    job.state = jobs_pb2.SUCCEEDED
    assert progress_text(job) == "jobs/x SUCCEEDED  12.4 %  " + lab_progress_text(job)


def test_durations_read_as_people_say_them():
    assert [duration_text(s) for s in (0.0, 0.3, 41.6, 185.0, 3725.0)] == [
        "unknown", "< 1 s", "42 s", "3 min 05 s", "1 h 02 min"]
