#!/usr/bin/env python3
"""A dashboard of graindemd's jobs: every few seconds, one line per job with its state, how far
it is, what it is doing and the time left.  python3 dashboard.py [--server HOST:PORT] [--once]"""
import argparse
import time

import graindem

p = argparse.ArgumentParser(description=__doc__)
p.add_argument("--server", default=None, help="graindemd address [$GRAINDEM_SERVER or 127.0.0.1:50051]")
p.add_argument("--interval", type=float, default=2.0, help="seconds between polls [2]")
p.add_argument("--once", action="store_true", help="print once and exit")
a = p.parse_args()
with graindem.Client(a.server) as client:
    while True:
        jobs = list(client.list(page_size=100))
        print(time.strftime("%H:%M:%S"), f"{len(jobs)} jobs,",
              sum(j.state == graindem.jobs_pb2.RUNNING for j in jobs), "running")
        for job in jobs:
            print("  " + graindem.progress_text(job))
        if a.once:
            break
        time.sleep(a.interval)
