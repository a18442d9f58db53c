#!/usr/bin/env python3
"""Streams one robot of a tagfleet dataset folder into a live tagfleet-agent.

What a robot's own software does (docs/live-robots.md): one JSON object per line, odometry and
reader inquiries in stamp order, with the dataset's field names and units. Python standard
library only.

  python3 deploy/examples/stream_robot.py --dataset out/drive --robot r1 --to tcp:127.0.0.1:7300

Exit status: 0 every line written, 1 failure (dataset, connection, the agent refused us),
2 bad usage.
"""
import argparse
import csv
import json
import os
import select
import socket
import sys
import time


def read_lines(dataset, robot):
    lines = []
    with open(os.path.join(dataset, "odometry.csv"), newline="") as f:
        rows = (r for r in f if r.strip() and not r.lstrip().startswith("#"))
        for row in csv.DictReader(rows):
            if row["robot"].strip() != robot:
                continue
            t = float(row["t"])
            odo = {"type": "odometry", "t": t, "x": float(row["x"]), "y": float(row["y"]),
                   "theta": float(row["theta"])}
            lines.append((t, 0, json.dumps(odo, separators=(",", ":"))))
    with open(os.path.join(dataset, "rfid.jsonl")) as f:
        for text in f:
            if not text.strip() or text.lstrip().startswith("#"):
                continue
            inquiry = json.loads(text)
            if inquiry.get("robot") != robot:
                continue
            out = {"type": "inquiry", "t": inquiry["t"], "reads": inquiry["reads"]}
            lines.append((float(inquiry["t"]), 1, json.dumps(out, separators=(",", ":"))))
    # Stamp order; at equal stamps odometry first.
    lines.sort(key=lambda item: (item[0], item[1]))
    return lines


def connect(to):
    if to == "-":
        return None
    if to.startswith("unix:"):
        s = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
        s.connect(to[5:])
        return s
    if to.startswith("tcp:"):
        host, _, port = to[4:].rpartition(":")
        return socket.create_connection((host.strip("[]"), int(port)))
    raise ValueError(f"--to {to!r}: expected tcp:HOST:PORT, unix:PATH or -")


def refusal(sock):
    """The one-line reason an agent sends before it closes a client it refuses."""
    try:
        sock.setblocking(False)
        return sock.recv(256).decode(errors="replace").strip()
    except OSError:
        return ""


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--dataset", required=True, help="dataset folder (docs/dataset-format.md)")
    parser.add_argument("--robot", default="r1")
    parser.add_argument("--to", default="-", help="tcp:HOST:PORT, unix:PATH or - (stdout)")
    parser.add_argument("--rate", type=float, default=1.0,
                        help="stream seconds per wall second; 0 = as fast as the agent reads")
    args = parser.parse_args()
    if args.rate < 0:
        parser.error("--rate must be >= 0")
    try:
        lines = read_lines(args.dataset, args.robot)
    except (OSError, ValueError, KeyError) as e:
        print(f"stream_robot.py: {args.dataset}: {e}", file=sys.stderr)
        return 1
    if not lines:
        print(f"stream_robot.py: robot {args.robot!r} has no data in {args.dataset}",
              file=sys.stderr)
        return 1
    try:
        sock = connect(args.to)
    except ValueError as e:
        print(f"stream_robot.py: {e}", file=sys.stderr)
        return 2
    except OSError as e:
        print(f"stream_robot.py: connecting to {args.to}: {e}", file=sys.stderr)
        return 1
    # The agent writes to a client only to refuse it (another client is streaming): look for
    # that before streaming rather than after the first writes fail.
    if sock is not None and select.select([sock], [], [], 0.3)[0]:
        why = refusal(sock)
        print(f"stream_robot.py: {args.to} refused the connection" + (f": {why}" if why else ""),
              file=sys.stderr)
        return 1
    start = time.monotonic()
    t0 = lines[0][0]
    written = 0
    for stamp, _, text in lines:
        if args.rate > 0:
            delay = start + (stamp - t0) / args.rate - time.monotonic()
            if delay > 0:
                time.sleep(delay)
        data = (text + "\n").encode()
        try:
            if sock is None:
                sys.stdout.buffer.write(data)
            else:
                # Blocks while the agent is not reading (its outbox is full): backpressure.
                sock.sendall(data)
        except OSError as e:
            why = refusal(sock) if sock is not None else ""
            print(f"stream_robot.py: after {written} line(s): {e}" + (f" (agent: {why})" if why else ""),
                  file=sys.stderr)
            return 1
        written += 1
    if sock is None:
        sys.stdout.flush()
    else:
        sock.shutdown(socket.SHUT_WR)
        sock.close()
    print(f"stream_robot.py: wrote {written} line(s) of robot {args.robot} in "
          f"{time.monotonic() - start:.1f} s", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
