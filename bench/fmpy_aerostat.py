"""Benchmark (not a test, run by `cargo xtask bench-fmu`): fmi2DoStep throughput of
Aerostat.fmu through fmpy, and the real-time factor of the paper's scenario, 200 s at 0.01 s.

Two figures: fmpy's `simulate_fmu` (its whole loop: inputs, stepping, recording) and a bare
FMU2Slave loop (set inputs, doStep, get outputs), which is what a Python master pays per step."""

import sys
import time
from math import sin

from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave

STOP, STEP = 200.0, 0.01


def main(path):
    n = round(STOP / STEP)
    t0 = time.perf_counter()
    simulate_fmu(path, stop_time=STOP, output_interval=STEP,
                 start_values={"f_cmd[1]": 10.0, "mu_cmd[1]": 1.5}, output=["x", "y", "psi"])
    wall = time.perf_counter() - t0
    print(f"fmpy simulate_fmu: {n} doSteps in {wall:.3f} s: {n / wall:.0f} steps/s, "
          f"real-time factor {STOP / wall:.0f}x")

    md = read_model_description(path)
    vrs = {v.name: v.valueReference for v in md.modelVariables}
    unzipped = extract(path)
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipped,
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName="bench")
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0, stopTime=STOP)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    inputs = [vrs["f_cmd[1]"], vrs["f_cmd[2]"], vrs["mu_cmd[1]"], vrs["mu_cmd[2]"]]
    outputs = [vrs["x"], vrs["y"], vrs["psi"], vrs["udot"]]
    t0 = time.perf_counter()
    for k in range(n):
        t = k * STEP
        fmu.setReal(inputs, [10.0, 10.0, 1.5, 1.0 + 0.1 * sin(0.1 * t)])
        fmu.doStep(currentCommunicationPoint=t, communicationStepSize=(k + 1) * STEP - t)
        fmu.getReal(outputs)
    wall = time.perf_counter() - t0
    fmu.terminate()
    fmu.freeInstance()
    print(f"fmpy FMU2Slave loop: {n} doSteps in {wall:.3f} s: {n / wall:.0f} steps/s, "
          f"real-time factor {STOP / wall:.0f}x")


if __name__ == "__main__":
    main(sys.argv[1])
