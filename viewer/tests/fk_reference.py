"""Forward kinematics of the rows of a run's CSV files, for the browser tests: the poses (4x4, world
frame) of every link at each requested time, computed by the irk module from the CSV's q columns.

usage: fk_reference.py SCENARIO RUN_FOLDER METHOD:T[,T...] ...   (or --urdf URDF --tip TIP --q Q)
prints {"METHOD": {"T": [[4x4], ...]}} with T as written in the CSV."""
import csv
import json
import sys

import irk


def main(argv):
    if argv[0] == "--urdf":
        urdf, tip, q = argv[1], argv[3], [float(v) for v in argv[5].split(",")]
        model = irk.RobotModel.from_urdf(urdf, tip=tip)
        print(json.dumps({"q": {"0": model.link_poses(q).tolist()}}))
        return
    scenario = irk.Scenario.load(argv[0])
    model = scenario.model
    m = model.num_joints
    out = {}
    for request in argv[2:]:
        method, times = request.split(":")
        wanted = {float(t) for t in times.split(",")}
        out[method] = {}
        with open(f"{argv[1]}/{method}.csv", newline="") as f:
            reader = csv.reader(f)
            header = next(reader)
            q_columns = [header.index(f"q{i}") for i in range(m)]
            for row in reader:
                t = float(row[0])
                if t in wanted:
                    q = [float(row[c]) for c in q_columns]
                    out[method][row[0]] = model.link_poses(q).tolist()
        missing = wanted - {float(t) for t in out[method]}
        if missing:
            raise SystemExit(f"fk_reference: {method}.csv has no row at t = {sorted(missing)}")
    print(json.dumps(out))


if __name__ == "__main__":
    main(sys.argv[1:])
