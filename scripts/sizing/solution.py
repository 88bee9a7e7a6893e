"""The sizing solver's outputs (sizing.solve): solution.json, report.md, cases.csv and the
plots. Like the sweep's, they depend only on the cases and the runs' results: a local run, a
Dask run and a resumed one give the same bytes."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

from sizing.report import selector_options
from sizing.search import MET, NOT_MET, REL_TOL, SCAN_RATIO, judge
from sizing.solve import Solution, lpm, shown, top_limit, variant

DEG = 180.0 / math.pi
SOLUTION = "solution.json"


def _param_start(model, name: str, default=None):
    v = model.variables.get(name)
    return default if v is None or v.start is None else v.start


def statuses(sol: Solution, cid: str) -> dict[str, str]:
    return {p.parameter: p.searches[cid].status() for p in sol.phases}


def combined(st: dict[str, str]) -> str:
    """`met` when every solved parameter was met; else the first one's status that was not."""
    return next((s for s in st.values() if s != MET), MET)


def solution_json(sol: Solution, cases) -> dict:
    """solution.json: per solved parameter the governing case, its minimum, the design factor,
    the required and installed values and the margin (SI units); per case its minimum of each
    solved parameter (null where not met) and its status."""
    s = sol.settings
    out: dict = {}
    for p in sol.phases:
        inst = s.installed.get(p.parameter)
        req = p.required
        out[p.parameter] = {
            "governing_case": p.governing, "minimum": p.minimum, "design_factor": s.design_factor,
            "required": req, "installed": inst,
            "margin": inst / req if inst is not None and req else None,
            "tracking_tolerance_deg": s.tolerance * DEG,
            "bracket": list(s.brackets[p.parameter]),
            "at": p.fixed,
        }
    rows = []
    for c in cases:
        st = statuses(sol, c.id)
        row = {"id": c.id}
        for p in sol.phases:
            row[p.parameter] = p.searches[c.id].found
        row["status"] = combined(st)
        row["statuses"] = st
        d = sol.at_design.get(c.id)
        if d is not None:
            row["meets_at_design_point"] = judge(d, s.tolerance).meets
        rows.append(row)
    out["cases"] = rows
    out["design_point"] = sol.design
    return out


def write(args, model, cases, case_file: str, sol: Solution, notes: list[str]) -> int:
    from sizing.cli import EXIT_FAILED_CASES, Failure, say

    out = args.out
    out.mkdir(parents=True, exist_ok=True)
    (out / SOLUTION).write_text(json.dumps(solution_json(sol, cases), indent=2, sort_keys=True) + "\n",
                                encoding="utf-8")
    write_csv(out / "cases.csv", sol, cases, model)
    (out / "report.md").write_text(report(sol, cases, case_file, model, notes), encoding="utf-8")
    if not args.no_plots:
        plots(args, sol, cases, model, out)
    say(f"wrote {out / 'report.md'}, {out / SOLUTION}, {out / 'cases.csv'}" + ("" if args.no_plots else
                                                                               " and the plots"))
    failed = [c.id for c in cases if combined(statuses(sol, c.id)).startswith("failed")]
    if failed:
        raise Failure(f"{len(failed)} cases failed in the FMU; they are listed in report.md", EXIT_FAILED_CASES)
    return 0


# ------------------------------------------------------------------------------- cases.csv

AT_DESIGN = ("max_tracking_error", "final_command_error", "peak_load_pressure", "peak_supply_flow",
             "settled_supply_flow", "peak_applied_torque")


def _cell(v) -> str:
    if v is None:
        return ""
    if isinstance(v, bool):
        return "true" if v else "false"
    return repr(v) if isinstance(v, float) else str(v)


def write_csv(path: Path, sol: Solution, cases, model):
    names = [p.parameter for p in sol.phases]
    header = ["id", "group", "description", "options", "status",
              *(f"{n}_{k}" for n in names for k in ("minimum", "status", "runs")),
              *(f"at_design_{k}" for k in AT_DESIGN), "at_design_meets", "at_design_flags", "settings"]
    with path.open("w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh, lineterminator="\n")
        w.writerow(header)
        for c in cases:
            st = statuses(sol, c.id)
            row = [c.id, c.group, c.description, selector_options(c, model, hydraulic=False), combined(st)]
            for p in sol.phases:
                s = p.searches[c.id]
                row += [_cell(s.found), st[p.parameter], str(len(s.values))]
            d = sol.at_design.get(c.id)
            if d is None or "error" in d:
                row += [""] * len(AT_DESIGN) + ["" if d is None else "false", d.get("error", "") if d else ""]
            else:
                o = judge(d, sol.settings.tolerance)
                row += [_cell(d.get(k)) for k in AT_DESIGN] + [_cell(o.meets), ";".join(o.flags)]
            row.append(json.dumps({k: c.json[k] for k in ("stop_time", "step", "parameters", "inputs")},
                                  sort_keys=True, separators=(",", ":")))
            w.writerow(row)


# ------------------------------------------------------------------------------- report.md


def _desc(c) -> str:
    return (c.description or "—").replace("|", "\\|")


def _pct(margin: float) -> str:
    return (f"the installed value is {100 * (1 - margin):.0f} % short of the requirement" if margin < 1
            else f"{100 * (margin - 1):.0f} % above the requirement")


def _unsolved(sol: Solution, name: str, what: str, model) -> str:
    """The headline of a parameter not solved: what the runs used, and what they showed."""
    flow = name == "supply_flow_limit"
    if flow:
        lim = _param_start(model, name, 0.0)
        used = "unlimited (`supply_flow_limit` 0)" if not lim else f"`supply_flow_limit` {shown(name, lim)}"
    else:
        used = f"each case's own `{name}` (the FMU's {shown(name, _param_start(model, name, 0.0))} unless it sets one)"
    text = f"- **{what}** (`{name}`): not solved; the runs used {used}"
    ok = [r for r in sol.at_design.values() if "error" not in r]
    if flow and ok:
        best = max(ok, key=lambda r: (r["peak_supply_flow"], r["id"]))
        text += (f"; at the design point the largest `peak_supply_flow` is {lpm(best['peak_supply_flow'])} "
                 f"(case `{best['id'].rsplit('@', 1)[0]}`)")
    return text + f". `--solve {name}` sizes it."


def _headline(sol: Solution, name: str, what: str, model) -> str:
    s, p = sol.settings, sol.phase(name)
    if p is None:
        return _unsolved(sol, name, what, model)
    lo, hi = s.brackets[name]
    inst = s.installed.get(name)
    at = f" at piston_area = {shown('piston_area', p.fixed['piston_area'])} (the required area)" \
        if "piston_area" in p.fixed else ""
    if p.minimum is None:
        return (f"- **{what}** (`{name}`){at}: no case meets the requirement anywhere in "
                f"[{shown(name, lo)}, {shown(name, hi)}]: no required value (valve or pump findings below).")
    text = (f"- **{what}** (`{name}`){at}: required **{shown(name, p.required)}** = minimum "
            f"{shown(name, p.minimum)} of case `{p.governing}` × design factor {s.design_factor:g}; ")
    if inst is None:
        hint = " (0, unlimited, in the FMU)" if name == "supply_flow_limit" else ""
        text += f"installed: none given{hint}, `--installed {name}=VALUE` compares one."
    else:
        m = inst / p.required
        text += f"installed {shown(name, inst)}: margin {m:.2f}, {_pct(m)}."
    return text


def report(sol: Solution, cases, case_file: str, model, notes: list[str]) -> str:
    s = sol.settings
    by_id = {c.id: c for c in cases}
    out: list[str] = []
    w = out.append
    w("# NoseWheelSteering sizing solution")
    w("")
    w(_headline(sol, "piston_area", "Actuator", model))
    w(_headline(sol, "supply_flow_limit", "Pump flow", model))
    for p in sol.phases:
        if p.parameter not in ("piston_area", "supply_flow_limit"):
            w(_headline(sol, p.parameter, p.parameter, model))
    gov = [f"{p.parameter} `{p.governing}` ({_desc(by_id[p.governing])}; {selector_options(by_id[p.governing], model, hydraulic=False)})"
           for p in sol.phases if p.governing]
    w("- **Governing cases**: " + ("; ".join(gov) if gov else "none (no case met the requirement)") +
      ". A case governs only by meeting the requirement at its minimum, with `model_valid` true throughout: "
      "never a flagged run, never a value clamped to the installed one.")
    opts: dict[str, int] = {}
    for c in cases:
        o = selector_options(c, model, hydraulic=False)
        opts[o] = opts.get(o, 0) + 1
    mix = "; ".join(f"{o}: {n} cases" for o, n in sorted(opts.items()))
    valve = (f"valve {_param_start(model, 'valve_rated_flow', 0) * 6e4:.0f} L/min at "
             f"{_param_start(model, 'valve_rated_pressure_drop', 0) / 1e5:.0f} bar, supply "
             f"{_param_start(model, 'system_pressure', 0) / 1e5:.0f} bar, return "
             f"{_param_start(model, 'return_pressure', 0) / 1e5:.0f} bar (unless a case sets them)")
    w(f"- **Model**: `hydraulic_model` = 1, the valve-controlled actuator (docs/model.md §6.3), in every run; "
      f"{valve}; {mix}.")
    brackets = ", ".join(f"`{n}` in [{shown(n, a)}, {shown(n, b)}]" for n, (a, b) in s.brackets.items())
    w(f"- **Requirement**: max |steer_angle_ref − steer_angle| ≤ {s.tolerance * DEG:.3f}° at every communication "
      f"point, |command − steer_angle| ≤ {s.tolerance * DEG:.3f}° at the end, `model_valid` true at every point; "
      f"searched {brackets} (scan ×{SCAN_RATIO:g}, bisection to {REL_TOL * 100:g} %).")
    w("")
    w(f"Case file `{case_file}`: {len(cases)} cases, {sol.simulations} simulations. FMU guid `{model.guid}`. "
      "Method, units and where the design factor comes from: docs/sizing.md.")
    w("")
    for note in notes:
        w(f"**Results file repaired.** {note}")
        w("")
    over = _overridden(cases, s)
    if over:
        w(over)
        w("")
    for p in sol.phases:
        _phase_detail(w, sol, p, by_id, model)
    _design(w, sol, cases)
    _table(w, sol, cases, model)
    w("## Plots")
    w("")
    w("- [`envelope.png`](envelope.png): peak load pressure against the pump flow of every case at the design "
      "point, with the supply pressure and the required (and installed) pump flow")
    w("- [`tracking.png`](tracking.png): steer-angle tracking of the case that governs the first solved "
      "parameter, at its minimum")
    w("")
    return "\n".join(out)


def _overridden(cases, s) -> str:
    ids = {}
    for c in cases:
        params = c.json["parameters"]
        for name in s.parameters + ["hydraulic_model"]:
            if name in params and not (name == "hydraulic_model" and params[name] == 1):
                ids.setdefault(name, []).append(c.id)
    if not ids:
        return ""
    parts = [f"`{n}` in {len(v)} ({', '.join(f'`{i}`' for i in v[:3])}{' …' if len(v) > 3 else ''})"
             for n, v in sorted(ids.items())]
    return ("Cases that set a parameter the solver sets itself, whose own value was replaced: " + "; ".join(parts)
            + ".")


def _phase_detail(w, sol: Solution, p, by_id, model):
    name = p.parameter
    st = {cid: s.status() for cid, s in sorted(p.searches.items())}
    counts: dict[str, int] = {}
    for v in st.values():
        key = v.split(":")[0]
        counts[key] = counts.get(key, 0) + 1
    w(f"## `{name}`: " + ", ".join(f"{n} {k}" for k, n in sorted(counts.items())))
    w("")
    if name == "piston_area" and p.governing:
        _stiffness(w, sol, p, by_id[p.governing], model)
    if p.governing:
        _by_option(w, sol, p, by_id, model)
    low = [cid for cid, s in p.searches.items() if s.at_lower_end]
    if low:
        w(f"{len(low)} cases meet the requirement at the bracket's lowest value, "
          f"{shown(name, sol.settings.brackets[name][0])}; their minimum may lie below it "
          f"({', '.join(f'`{c}`' for c in sorted(low)[:5])}{' …' if len(low) > 5 else ''}).")
        w("")
    unmet = [cid for cid, v in st.items() if v == NOT_MET]
    tol = sol.settings.tolerance
    lo, hi = (shown(name, x) for x in sol.settings.brackets[name])
    hold = [cid for cid in unmet if top_limit(p.searches[cid], tol) == "hold"]
    motion = [cid for cid in unmet if cid not in hold]
    at = p.fixed.get("piston_area")
    where = f" with the required area {shown('piston_area', at)}" if at else ""
    if motion:
        if name == "piston_area":
            w(f"**Valve or pump findings.** No piston area in [{lo}, {hi}] meets {_these(len(motion))}. At "
              f"the top of the bracket the wheel reaches its command in the end but lags by more than the "
              f"tolerance on the way: the flow limits it, not the pressure. Below the top the piston has less "
              f"torque, above it it needs still more flow: where the load (`load_stiffness`·δ at large angles, "
              f"the tyre at low speed) asks for an area whose steering-rate flow the servo valve cannot pass, no "
              f"area does. The servo valve's rated flow, the supply, or the command rate must change, not the "
              f"piston.")
        else:
            w(f"**Valve or pump findings.** No `{name}` in [{lo}, {hi}] meets {_these(len(motion))}{where}: "
              f"at the top of the bracket the wheel reaches its command in the end but lags on the way. The "
              f"limit there is the servo valve (or, at a piston area above the case's own interval of areas, "
              f"the flow that piston needs), not the pump.")
        _unmet_table(w, motion, p, by_id, model, tol)
    if hold:
        w(f"Not met in [{lo}, {hi}]{where}, and at the bracket's top the final steer angle is still more than "
          f"the tolerance short of the command: the case needs a value above the bracket (a wider "
          f"`--bracket {name}=LO,HI` tells whether one meets it){'' if name == 'piston_area' else ', or a larger piston'}.")
        _unmet_table(w, hold, p, by_id, model, tol)
    invalid = {}
    for cid, v in st.items():
        if v.startswith("invalid"):
            invalid.setdefault(v.split(": ", 1)[1], []).append(cid)
    if invalid:
        w("Outside the model's validity (docs/model.md §7): these cases ran with a validity flag on, so "
          "they cannot meet the requirement and cannot govern:")
        w("")
        for flags, ids in sorted(invalid.items()):
            w(f"- `{flags}`: {_n(len(ids), 'case')} ({_ids(ids, 8)})")
        w("")
    failed = [(cid, v) for cid, v in st.items() if v.startswith("failed")]
    if failed:
        diverged = sum(1 for _, v in failed if "non-finite" in v)
        w("Failed in the FMU" + (f" ({diverged} with a step that went non-finite: at a large `piston_area` the "
                                 "castor bypass's time constant C castor_damping/(A r)² falls below the stability "
                                 "limit of the RK4 substep, docs/model.md §6.3; with `integrator` = 0 halve "
                                 "`max_internal_step` for these cases to search above it, or run them with "
                                 "`integrator` = 1, which leaves the fixed substeps there, §8.2)" if diverged else "") + ":")
        w("")
        w("| case | message |")
        w("|---|---|")
        for cid, v in failed:
            w(f"| `{cid}` | {v.split(': ', 1)[1].replace('|', '/')} |")
        w("")


def _stiffness(w, sol: Solution, p, case, model):
    """How much of the governing area the paper's load_stiffness·δ term takes."""
    r = p.searches[case.id].found_result
    params = case.json["parameters"]
    if r is None or params.get("scrub_model", _param_start(model, "scrub_model", 0)) != 0:
        return
    k = params.get("load_stiffness", _param_start(model, "load_stiffness", 0.0))
    dp = (params.get("system_pressure", _param_start(model, "system_pressure", 0.0))
          - params.get("return_pressure", _param_start(model, "return_pressure", 0.0)))
    torque = p.minimum * r["pinion_radius"] * dp
    if torque <= 0:
        return
    held = k * abs(r["final_steer_angle"])
    w(f"Case `{case.id}` governs: at its final steer angle, {abs(r['final_steer_angle']) * DEG:.2f}°, the paper's "
      f"`load_stiffness`·δ ({k:g} N·m/rad) alone is {held / 1e3:.1f} kN·m, {100 * held / torque:.0f} % of the "
      f"{torque / 1e3:.1f} kN·m that its minimum area gives at the supply less the return pressure"
      + ("; the tyre and the motion take the rest" if held < 0.98 * torque else "")
      + " (docs/model.md §3; the scrub model, §6.2, replaces that term by a tyre twist that scrubs).")
    w("")


def _standstill(case, model) -> bool:
    """A standstill (vx below vx_min at some time) without the scrub model: docs/model.md §2
    says such torques are no sizing figures (the tyre is computed as rolling at vx_min)."""
    from sizing.report import Row, _min_speed

    params = case.json["parameters"]
    if params.get("scrub_model", _param_start(model, "scrub_model", 0)) != 0:
        return False
    return _min_speed(Row(case, {}), model) < params.get("vx_min", _param_start(model, "vx_min", 0.1))


def _by_option(w, sol: Solution, p, by_id, model):
    """The governing case of each set of model options, and without the standstills that
    docs/model.md §2 does not count as sizing figures."""
    name = p.parameter
    groups: dict[str, list[str]] = {}
    for cid, s in sorted(p.searches.items()):
        if s.found is not None:
            groups.setdefault(selector_options(by_id[cid], model, hydraulic=False), []).append(cid)
    w("| model options | cases met | governing case | its minimum |")
    w("|---|---|---|---|")
    for opts, ids in sorted(groups.items()):
        best = min(ids, key=lambda c: (-p.searches[c].found, c))
        w(f"| {opts} | {len(ids)} | `{best}` | {shown(name, p.searches[best].found)} |")
    w("")
    still = [cid for ids in groups.values() for cid in ids if _standstill(by_id[cid], model)]
    if p.governing in still:
        rest = [cid for ids in groups.values() for cid in ids if cid not in still]
        alt = min(rest, key=lambda c: (-p.searches[c].found, c)) if rest else None
        w(f"The governing case is a standstill without the scrub model, one of {len(still)} met cases whose "
          "torques docs/model.md §2 counts as no sizing figures (the tyre is computed as rolling at vx_min)"
          + (f"; without them `{alt}` governs with {shown(name, p.searches[alt].found)}." if alt else "."))
        w("")


def _unmet_table(w, ids, p, by_id, model, tol):
    w("")
    w("| case | description | model options | at the bracket's top: max tracking error, final error |")
    w("|---|---|---|---|")
    for cid in ids:
        r = p.searches[cid].top or {}
        fe = r.get("final_command_error")
        top = (f"{r['max_tracking_error'] * DEG:.2f}°, " + ("in castor" if fe is None else f"{fe * DEG:.2f}°")
               if "max_tracking_error" in r else r.get("error", "—"))
        w(f"| `{cid}` | {_desc(by_id[cid])} | {selector_options(by_id[cid], model, hydraulic=False)} | {top} |")
    w("")


def _these(n: int) -> str:
    return "this case" if n == 1 else f"these {n} cases"


def _n(n: int, word: str) -> str:
    return f"{n} {word}{'' if n == 1 else 's'}"


def _ids(ids: list[str], n: int = 10) -> str:
    return ", ".join(f"`{i}`" for i in ids[:n]) + (f" and {len(ids) - n} more" if len(ids) > n else "")


def _design(w, sol: Solution, cases):
    if not sol.at_design:
        return
    s = sol.settings
    point = ", ".join(f"`{n}` = {shown(n, v)}" for n, v in sol.design.items())
    w(f"## At the design point ({point})")
    w("")
    res = {c.id: sol.at_design[c.id] for c in cases}
    ok = {cid: r for cid, r in res.items() if "error" not in r}
    first = sol.phases[0]
    met = [c.id for c in cases if first.searches[c.id].found is not None]
    meets = [cid for cid in met if cid in ok and judge(ok[cid], s.tolerance).meets]
    lost = [cid for cid in met if cid in ok and cid not in meets]
    errors = sorted(cid for cid, r in res.items() if cid not in ok and r.get("error_kind") != "initialization")
    w(f"Every case ran once more with the required values. Of the {len(met)} cases that met the requirement at "
      f"their own minimum `{first.parameter}`, {len(meets)} meet it at the design point.")
    if lost:
        w(f"{len(lost)} do not ({_ids(lost)}): the values that meet a case form an interval, and the design "
          "point lies beyond theirs; with a fixed servo valve a larger piston needs more flow to follow the "
          "command than the valve passes. A design factor on the area asks for a valve to match.")
    if errors:
        why = res[errors[0]]["error"]
        w(f"{_n(len(errors), 'case')} failed in the FMU there ({_ids(errors)}); the first said: "
          f"{why.replace('|', '/')}. "
          "A step that goes non-finite at a large area is the stiffness limit of docs/model.md §6.3 (the castor "
          "bypass's time constant falls as 1/(A r)²): with `integrator` = 0 halve `max_internal_step` for such "
          "cases, or run them with `integrator` = 1 (docs/model.md §8.2).")
    w("")
    if ok:
        def top(key):
            best = max(ok.values(), key=lambda r: (r[key], r["id"]))
            return best[key], best["id"].rsplit("@", 1)[0]

        pl, pc = top("peak_load_pressure")
        qs, qc = top("peak_supply_flow")
        qr, rc = top("settled_supply_flow")
        w("| quantity at the design point | largest | case |")
        w("|---|---|---|")
        w(f"| peak load pressure | {pl / 1e5:.2f} bar | `{pc}` |")
        w(f"| peak supply flow (`peak_supply_flow`: every internal point, free castor excluded) | "
          f"{qs * 6e4:.2f} L/min | `{qc}` |")
        w(f"| supply flow of the steady motion (`supply_flow` 10 ms or more after an input change) | "
          f"{qr * 6e4:.2f} L/min | `{rc}` |")
        w("")


def _table(w, sol: Solution, cases, model, top: int = 20):
    first = sol.phases[0]
    ranked = sorted((c for c in cases if first.searches[c.id].found is not None),
                    key=lambda c: (-first.searches[c.id].found, c.id))
    if not ranked:
        return
    names = [p.parameter for p in sol.phases]
    w(f"## Top {min(top, len(ranked))} cases by minimum `{first.parameter}`")
    w("")
    w("| # | case | description | model options | " + " | ".join(f"minimum `{n}`" for n in names) + " |")
    w("|---|---|---|---|" + "---|" * len(names))
    for k, c in enumerate(ranked[:top], 1):
        vals = " | ".join(shown(p.parameter, p.searches[c.id].found) if p.searches[c.id].found is not None
                          else p.searches[c.id].status() for p in sol.phases)
        w(f"| {k} | `{c.id}` | {_desc(c)} | {selector_options(c, model, hydraulic=False)} | {vals} |")
    w("")
    w("Every case, with its status, minimum and the figures at the design point: `cases.csv` (SI units).")
    w("")


# ----------------------------------------------------------------------------------- plots


def plots(args, sol: Solution, cases, model, out: Path):
    from sizing import plots as pl
    from sizing import runner

    s = sol.settings
    if sol.at_design:
        points = []
        for c in cases:
            r = sol.at_design[c.id]
            if "error" in r:
                continue
            o = judge(r, s.tolerance)
            points.append(pl.Point(c.group, r["peak_supply_flow"] * 6e4, r["peak_load_pressure"] / 1e5,
                                   o.meets))
        flows = {}
        q = sol.phase("supply_flow_limit")
        if q is not None and q.required:
            flows["required pump flow"] = q.required * 6e4
        inst = s.installed.get("supply_flow_limit")
        if inst:
            flows["installed pump flow"] = inst * 6e4
        qr, dpr = _param_start(model, "valve_rated_flow", 0.0), _param_start(model, "valve_rated_pressure_drop", 0.0)
        ps_, pr_ = _param_start(model, "system_pressure", 0.0), _param_start(model, "return_pressure", 0.0)
        if qr and dpr and ps_ > pr_:
            # the most the servo valve passes: fully open, against no load (docs/model.md §6.3)
            flows["servo valve, fully open, no load"] = qr * math.sqrt((ps_ - pr_) / dpr) * 6e4
        ps = _param_start(model, "system_pressure", 2.1e7) / 1e5
        point = ", ".join(f"{n} = {shown(n, v)}" for n, v in sol.design.items())
        pl.pressure_flow(points, out / "envelope.png", f"At the design point ({point})",
                         "peak supply flow (peak_supply_flow) [L/min]", ps, flows,
                         hollow="hollow: does not meet the requirement there")
    gov = next((p for p in sol.phases if p.governing), None)
    if gov is not None:
        case = next(c for c in cases if c.id == gov.governing)
        values = {**gov.fixed, gov.parameter: gov.minimum}
        csv_path = out / "series" / "governing.csv"
        runner.series(str(args.nws_case), str(args.fmu), variant(case.json, values), csv_path)
        pl.tracking(pl.read_series(csv_path), f"{case.id} at {gov.parameter} = {shown(gov.parameter, gov.minimum)}",
                    out / "tracking.png", tolerance_deg=s.tolerance * DEG)
