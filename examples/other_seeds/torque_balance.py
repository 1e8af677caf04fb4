#!/usr/bin/env python3
"""The drive torque against the moment of the bed's weight, from observer/wall_load's CSV: in a steady regime they
balance unless the contacts exert a net torque on the bed (docs/physics.md §2.5).

  torque_balance.py WALL_LOAD_CSV [FROM_S]      (means over rows with time_s >= FROM_S, default 1.5)
"""
import csv, sys

rows = list(csv.DictReader(open(sys.argv[1])))
start = float(sys.argv[2]) if len(sys.argv) > 2 else 1.5
for wall in sorted({r["wall"] for r in rows}):
    sel = [r for r in rows if r["wall"] == wall and float(r["time_s"]) >= start]
    if not sel:
        sys.exit(f"no rows of wall {wall} from {start} s on")
    drive = sum(float(r["drive_torque_Nm"]) for r in sel) / len(sel)
    weight = sum(float(r["weight_torque_Nm"]) for r in sel) / len(sel)
    power = sum(float(r["drive_power_W"]) for r in sel) / len(sel)
    print(f"{wall}: {len(sel)} rows from {start} s: drive torque {drive:.6g} N m, moment of the weight {weight:.6g} N m, "
          f"drive / -weight = {-drive / weight:.4f}, drive power {power:.4g} W")
