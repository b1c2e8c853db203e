#!/usr/bin/env python3
"""Adds to ../a02.json the claim that compares the N-four-bar's motion with its exact
one-degree-of-freedom solution (docs/benchmarks.md, A02), computed here independently of talus.

The linkage is a chain of parallelograms: every crank turns by the same angle theta about its
ground pivot and every coupler translates with the cranks' tips. With crank length L, the cranks'
moments of inertia about their centres I (about the axis of the plane) and masses m, the couplers'
masses M, and gravity g along -y:
  kinetic energy    T = 1/2 J theta'^2,   J = sum over cranks (I + m L^2/4) + sum over couplers M L^2
  potential energy  V = g sin(theta) G,   G = sum over cranks m L/2 + sum over couplers M L
so  J theta'' = -g G cos(theta). It is integrated with the classical Runge-Kutta method at
h = 1e-5 s (its error at that step is below 1e-12 rad over the 10 s), from the model file's
initial state: theta(0) from the first crank's centre of mass, theta'(0) its angular velocity.
The claim compares the first crank's centre of mass, (L/2)(cos theta, sin theta), the observed
body's x and y in talus's time series, at t = 2, 4, 6, 8 and 10 s. The library's own criterion is
the position of B0, the first crank's tip, within 1e-3 m of its reference (high precision); the
claim asks 1e-5 m of the centre of mass, which is half B0's error.
Run: python3 experiments/benchmarks/models/a02_reference.py
"""
import json
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))
MODEL = os.path.join(HERE, "a02_four_bar.json")
EXPERIMENT = os.path.join(HERE, "..", "a02.json")
L = 1.0
TIMES = [2.0, 4.0, 6.0, 8.0, 10.0]
TOLERANCE_M = 1e-5


def solve(model):
    g = -model["gravity_m_s2"][1]
    J = G = 0.0
    theta = omega = None
    for b in model["bodies"]:
        if b["name"].startswith("crank"):
            J += b["inertia_kg_m2"][2] + b["mass_kg"] * L * L / 4
            G += b["mass_kg"] * L / 2
            if theta is None:
                theta = math.atan2(b["position_m"][1], b["position_m"][0])
                omega = b["angular_velocity_rad_s"][2]
        elif b["name"].startswith("coupler"):
            J += b["mass_kg"] * L * L
            G += b["mass_kg"] * L

    def f(th, w):
        return w, -g * G * math.cos(th) / J

    h = 1e-5
    steps = {int(round(t / h)): t for t in TIMES}
    out = {}
    th, w = theta, omega
    for s in range(1, max(steps) + 1):
        k1 = f(th, w)
        k2 = f(th + h / 2 * k1[0], w + h / 2 * k1[1])
        k3 = f(th + h / 2 * k2[0], w + h / 2 * k2[1])
        k4 = f(th + h * k3[0], w + h * k3[1])
        th += h / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
        w += h / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
        if s in steps:
            out[steps[s]] = (L / 2 * math.cos(th), L / 2 * math.sin(th))
    return out


def main():
    with open(MODEL) as f:
        model = json.load(f)
    ref = solve(model)
    numbers, tests, errors = {}, [], []
    for t in TIMES:
        for k, column in enumerate(("x", "y")):
            name = f"{column}_{t:g}s"
            numbers[name] = {"metric": "value_at", "case": "benchmark/reference", "column": column, "time_s": t}
            numbers[name + "_exact"] = ref[t][k]
            errors.append({"metric": "abs", "of": {"metric": "difference", "of": [name, name + "_exact"]}})
            tests.append({"test": "within", "a": name, "b": name + "_exact", "tolerance": TOLERANCE_M})
    numbers["max_error_m"] = {"metric": "max_of", "of": errors}
    claim = {
        "id": "A02-trajectory",
        "statement": "The first crank's centre of mass follows the exact one-degree-of-freedom solution of the parallelogram "
                     "linkage within 1e-5 m at t = 2, 4, 6, 8 and 10 s, through the singular positions (the benchmark's "
                     "trajectory criterion, 1e-3 m on B0, is met with room).",
        "detail": "x and y of crank0's centre of mass against (L/2)(cos theta, sin theta), theta from J theta'' = -g G cos theta "
                  "integrated independently (models/a02_reference.py); max_error_m is the largest difference, m",
        "numbers": numbers,
        "test": {"test": "all", "of": tests},
    }
    with open(EXPERIMENT) as f:
        experiment = json.load(f)
    experiment["claims"] = [c for c in experiment["claims"] if c.get("id") != claim["id"]] + [claim]
    with open(EXPERIMENT, "w") as f:
        f.write(json.dumps(experiment, indent=1, ensure_ascii=False) + "\n")


if __name__ == "__main__":
    main()
