"""Human-readable progress lines: the same text ``graindem watch`` prints (client/lab_submit.cc,
LabProgressText and DurationText), from a graindem.v1.Job message."""

from graindem.v1 import jobs_pb2

_ACCURACY = {jobs_pb2.ACCURACY_FAST: "fast", jobs_pb2.ACCURACY_DEFAULT: "default",
             jobs_pb2.ACCURACY_ACCURATE: "accurate", jobs_pb2.ACCURACY_CAMPAIGN: "campaign"}


def duration_text(seconds):
    """A wall-clock duration as people say it: "< 1 s", "42 s", "3 min 05 s", "1 h 02 min"."""
    if not seconds > 0:
        return "unknown"
    s = int(seconds + 0.5)
    if s < 1:
        return "< 1 s"
    if s < 60:
        return f"{s} s"
    if s < 3600:
        return f"{s // 60} min {s % 60:02d} s"
    return f"{s // 3600} h {(s % 3600) // 60:02d} min"


def _accuracy_text(spec):
    specimen = shear = jobs_pb2.ACCURACY_UNSPECIFIED
    kind = spec.WhichOneof("kind")
    if kind == "specimen":
        specimen = spec.specimen.accuracy
    elif kind == "shear_test":
        if spec.shear_test.HasField("specimen"):
            specimen = spec.shear_test.specimen.accuracy
        shear = spec.shear_test.shear.accuracy
    elif kind == "campaign":
        specimen = spec.campaign.specimen.accuracy
        shear = spec.campaign.shear.accuracy
    a, b = _ACCURACY.get(specimen, ""), _ACCURACY.get(shear, "")
    if not a or not b or a == b:
        return a or b
    return f"specimen {a}, shear {b}"


def lab_progress_text(job):
    """The figures of a laboratory job's current stage: the stress reached against the target
    and, once the servo holds it, the equilibrium criteria as they converge (consolidation); the
    shear ratio reached of the final one, τ and σn (shear)."""
    p = job.progress
    test = f"test {p.test_index}/{p.test_count} " if p.test_count > 0 else ""
    target = f" of {p.target_stress_pa / 1e3:.3f}" if p.target_stress_pa > 0 else ""
    if p.stage == "shear":
        text = (f"{test}shear {100 * p.shear_ratio:.2f} %  tau {p.shear_stress_pa / 1e3:.3f} kPa  "
                f"sigma_n {p.normal_stress_pa / 1e3:.3f}{target} kPa  e {p.void_ratio:.4f}")
    elif p.stage == "consolidation" and p.phase == "servo" and p.equilibrium.checks == 0:
        text = (f"{test}consolidation, servo to equilibrium: sigma_v "
                f"{p.normal_stress_pa / 1e3:.3f}{target} kPa  first equilibrium check pending  "
                f"e {p.void_ratio:.4f}")
    elif p.stage == "consolidation" and p.phase == "servo":
        q = p.equilibrium
        text = (f"{test}consolidation, servo to equilibrium: sigma_v "
                f"{q.stress_pa / 1e3:.3f}{target} kPa (within {100 * q.stress_tolerance:g} %)  "
                f"UFR {q.unbalanced_force_ratio:.1e} (<= {q.max_unbalanced_force_ratio:.0e})  "
                f"Ek/Ec {q.kinetic_energy_ratio:.1e} (<= {q.max_kinetic_energy_ratio:.0e})  "
                f"checks passed {q.checks_passed}/{q.checks_required} in a row  e {p.void_ratio:.4f}")
    elif p.stage == "consolidation":
        expect = (f" (stops near {1e3 * p.expected_height_m:.1f} mm)"
                  if p.expected_height_m > 0 else "")
        text = (f"{test}consolidation, walls closing: sigma_v {p.normal_stress_pa / 1e3:.3f}"
                f"{target} kPa  height {1e3 * p.height_m:.2f} mm{expect}  e {p.void_ratio:.4f}")
    else:
        text = f"{test}{p.stage}"
    accuracy = _accuracy_text(job.spec)
    return text + ("  accuracy " + accuracy if accuracy else "")


def steps_text(p):
    """"step 12300 of ~110000 (2450 steps/s)" for a laboratory job; "" when unknown."""
    if p.job_total_steps <= 0:
        return ""
    rate = f" ({p.time_steps_per_second:.0f} steps/s)" if p.time_steps_per_second > 0 else ""
    return f"step {p.job_step} of ~{p.job_total_steps}{rate}"


def progress_text(job):
    """One line for a job, as ``graindem watch`` prints it when its output is not a terminal:
    name, state, the overall fraction, the stage's figures, the steps and the time left."""
    from graindem.v1 import jobs_pb2 as pb
    p = job.progress
    state = pb.JobState.Name(job.state)
    if job.kind == pb.JOB_KIND_SCENE:
        return (f"{job.name} {state} step {p.step}/{p.total_steps} t = {p.simulated_time_s:.6g} s "
                f"fraction {p.fraction:.3f} kinetic energy {p.kinetic_energy_j:.4e} J")
    line = f"{job.name} {state} {100 * p.fraction:5.1f} %  {lab_progress_text(job)}"
    if job.state != pb.RUNNING:
        return line
    steps = steps_text(p)
    if steps:
        line += "  " + steps
    return line + f"  ETA {duration_text(p.eta_s)}"
