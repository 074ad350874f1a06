"""Couple RehabController.fmu with any leg FMU that follows the interface contract, with fmpy.

    python examples/cosim_fmpy.py target/fmu/RehabController.fmu target/fmu/Leg2Dof.fmu \\
        --stop 30 --csv run.csv --png run.png

A leg whose variables have other names is coupled by mapping each contract name onto the
leg's own (only the names that differ are needed):

    python examples/cosim_fmpy.py target/fmu/RehabController.fmu MyLeg.fmu \\
        --map q1=hip_angle --map q2=knee_angle --map tau1=hip_torque ...

The coupling is the contract's (Gauss-Seidel, h = 1 ms): at each communication point t read
the leg's q, dq, F_h -> set them on the controller -> controller doStep(t, h) -> read its
command tau, q_des, dq_des -> set it on the leg -> leg doStep(t, h). The values must be SI
(rad, rad/s, N, N.m), F_h at the robot end in the frame of the kinematics.
"""

import argparse
import csv
import sys

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

LEG_TO_CONTROLLER = ["q1", "q2", "dq1", "dq2", "Fh_x", "Fh_y"]
CONTROLLER_TO_LEG = ["tau1", "tau2", "q_des1", "q_des2", "dq_des1", "dq_des2"]
# Recorded by default: the controller's contract outputs, then the leg's.
RECORD = (
    CONTROLLER_TO_LEG + ["alpha", "beta", "mode", "cycle", "e_norm"] + LEG_TO_CONTROLLER
)


class Slave:
    """One FMU instance: its variables by contract name, parameters set, initialised."""

    def __init__(self, path, params=None, names=None):
        self.md = read_model_description(path)
        self.names = names or {}  # contract name -> this FMU's name
        self.var = {v.name: v for v in self.md.modelVariables}
        self.fmu = FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=extract(path),
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=self.md.modelName,
        )
        self.fmu.instantiate()
        self.fmu.setupExperiment(startTime=0.0)
        for name, value in (params or {}).items():
            self.set(name, value)
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()

    def variable(self, name):
        return self.var.get(self.names.get(name, name))

    def vrs(self, names):
        missing = [n for n in names if self.variable(n) is None]
        if missing:
            raise KeyError(
                f"{self.md.modelName} has no variable for {missing} (use --map)"
            )
        return [self.variable(n).valueReference for n in names]

    def set(self, name, value):
        """Set a parameter from a number or text, as its type wants."""
        v = self.variable(name)
        if v is None:
            raise KeyError(f"{self.md.modelName} has no variable {name}")
        if v.type == "Real":
            self.fmu.setReal([v.valueReference], [float(value)])
        elif v.type in ("Integer", "Enumeration"):
            self.fmu.setInteger([v.valueReference], [int(value)])
        elif v.type == "Boolean":
            self.fmu.setBoolean(
                [v.valueReference], [str(value).lower() in ("1", "true")]
            )
        else:
            self.fmu.setString([v.valueReference], [str(value)])

    def reader(self, names, places):
        """A function that reads `names` into row[places[i]] as floats (one call per type)."""
        groups = {}
        for place, n, vr in zip(places, names, self.vrs(names)):
            groups.setdefault(self.variable(n).type, []).append((place, vr))
        get = {
            "Real": self.fmu.getReal,
            "Integer": self.fmu.getInteger,
            "Enumeration": self.fmu.getInteger,
            "Boolean": self.fmu.getBoolean,
        }

        def read(row):
            for ty, items in groups.items():
                for (place, _), value in zip(items, get[ty]([vr for _, vr in items])):
                    row[place] = float(value)

        return read

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()


def cosimulate(controller, leg, stop, step=1e-3, record=RECORD, every=1, jacobi=False):
    """Co-simulate from 0 to `stop`; returns (["time"] + record, rows), a row every `every`
    steps. A row at t holds the leg's outputs at t and the controller's command for [t, t+h]
    (each recorded name is looked up in the controller first, then in the leg).
    jacobi=True steps the leg on the command of the previous point instead (one step of delay,
    as masters that step every FMU on the last point's values do)."""
    leg_out, ctrl_in = leg.vrs(LEG_TO_CONTROLLER), controller.vrs(LEG_TO_CONTROLLER)
    ctrl_out, leg_in = controller.vrs(CONTROLLER_TO_LEG), leg.vrs(CONTROLLER_TO_LEG)
    # each recorded name from the controller if it has it, else from the leg
    of_ctrl = [n for n in record if controller.variable(n) is not None]
    of_leg = [n for n in record if controller.variable(n) is None]
    place = {n: 1 + i for i, n in enumerate(record)}
    read_ctrl = controller.reader(of_ctrl, [place[n] for n in of_ctrl])
    read_leg = leg.reader(of_leg, [place[n] for n in of_leg])
    rows = []
    for k in range(int(round(stop / step))):
        t = k * step
        command = controller.fmu.getReal(ctrl_out) if jacobi else None
        controller.fmu.setReal(ctrl_in, leg.fmu.getReal(leg_out))
        controller.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=step)
        if k % every == 0:
            row = [t] + [0.0] * len(record)
            read_ctrl(row)
            read_leg(row)
            rows.append(row)
        if not jacobi:
            command = controller.fmu.getReal(ctrl_out)
        leg.fmu.setReal(leg_in, command)
        leg.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=step)
    return ["time"] + list(record), rows


INTEGERS = {
    "mode",
    "cycle",
    "resume",
    "supervisor_stop",
}  # written without a decimal point


def write_csv(path, names, rows):
    ints = [i for i, n in enumerate(names) if n in INTEGERS]
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(names)
        for row in rows:
            row = list(row)
            for i in ints:
                row[i] = int(row[i])
            w.writerow(row)


def plot(path, names, rows):
    """Joint angles against the target, the torques and the mode, over time."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    col = {n: [r[i] for r in rows] for i, n in enumerate(names)}
    t = col["time"]
    fig, ax = plt.subplots(3, 1, sharex=True, figsize=(9, 7))
    for j in ("1", "2"):
        ax[0].plot(t, col["q" + j], label="q" + j)
        ax[0].plot(t, col["q_des" + j], "--", label="q_des" + j)
        ax[1].plot(t, col["tau" + j], label="tau" + j)
    ax[2].step(t, col["mode"], where="post")
    ax[2].set_yticks([0, 1, 2])
    ax[0].set_ylabel("angle [rad]")
    ax[1].set_ylabel("torque [N.m]")
    ax[2].set_ylabel("mode\n0 stop, 1 robot, 2 patient")
    ax[2].set_xlabel("t [s]")
    ax[0].legend(ncol=4)
    ax[1].legend()
    fig.tight_layout()
    fig.savefig(path, dpi=100)


def pairs(items):
    return dict(item.split("=", 1) for item in items)


def main(argv=None):
    p = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    p.add_argument("controller", help="RehabController.fmu")
    p.add_argument("leg", help="a leg FMU that follows the contract")
    p.add_argument(
        "--stop", type=float, default=30.0, help="stop time [s] (default 30)"
    )
    p.add_argument("--step", type=float, default=1e-3, help="communication step [s]")
    p.add_argument(
        "--map",
        action="append",
        default=[],
        metavar="CONTRACT=LEG",
        help="the leg's name of a contract variable",
    )
    p.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help="a controller parameter",
    )
    p.add_argument(
        "--leg-set",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help="a leg parameter",
    )
    p.add_argument(
        "--every", type=int, default=10, help="record every N-th step (default 10)"
    )
    p.add_argument(
        "--csv", default="cosim.csv", help="CSV to write (default cosim.csv)"
    )
    p.add_argument("--png", help="also plot the run into this PNG (needs matplotlib)")
    args = p.parse_args(argv)

    controller = Slave(args.controller, params=pairs(args.set))
    leg = Slave(args.leg, params=pairs(args.leg_set), names=pairs(args.map))
    try:
        names, rows = cosimulate(
            controller, leg, args.stop, args.step, every=args.every
        )
    except KeyError as e:
        sys.exit(f"cosim_fmpy: {e.args[0]}")
    controller.close()
    leg.close()
    write_csv(args.csv, names, rows)
    if args.png:
        plot(args.png, names, rows)
    modes = [int(r[names.index("mode")]) for r in rows]
    switches = [
        (rows[i][0], modes[i]) for i in range(1, len(modes)) if modes[i] != modes[i - 1]
    ]
    print(f"wrote {args.csv} ({len(rows)} rows); mode switches (t, mode): {switches}")


if __name__ == "__main__":
    main()
