"""The paper from Python: paper() computes what `switchyard paper` computes (the same pair
verdicts, plan and references as the command line's paper-results.json), and writes the
figures as the command line does."""

import json
import struct

import switchyard as sy


def test_paper_equals_the_command_line(source_dir):
    got = sy.paper(monte_carlo_runs=20, figures=False)
    assert got["matches_paper"] and not got["figures_written"]
    assert got["report"].startswith("== switchyard: the helicopter")
    r = got["results"]
    assert [p["match"] for p in r["pairs"]] == [True] * 16
    assert r["plan"]["computed"] == r["plan"]["paper"] == "q1 -> q2 -> q3"
    assert r["monte_carlo"]["runs"] == 20 and r["monte_carlo"]["reached"] == 20
    # figures/paper-results.json is what `./run.sh paper` (switchyard paper) wrote: everything
    # but the Monte Carlo tally and the timings is the same computation.
    cli = json.loads((source_dir / "figures" / "paper-results.json").read_text())
    for key in ["modes", "pairs", "plan", "links", "submodes", "paper_references"]:
        assert r[key] == cli[key], key


def test_paper_writes_its_results_and_figures(out_dir):
    d = out_dir / "paper-python"
    got = sy.paper(d, monte_carlo_runs=20)
    assert got["matches_paper"] and got["figures_written"]
    assert json.loads((d / "paper-results.json").read_text()) == got["results"]
    for stem in ["fig1_consistent_switching", "fig4_initial_sets", "fig5a_reach_hover_cruise", "fig6_consistent_graph",
                 "fig7_time_series"]:
        png = (d / f"{stem}.png").read_bytes()
        assert png[:8] == b"\x89PNG\r\n\x1a\n"
        width, height = struct.unpack(">II", png[16:24])
        assert width >= 400 and height >= 300 and len(png) > 20_000, (stem, width, height, len(png))
        assert (d / f"{stem}.svg").stat().st_size > 10_000 and (d / f"{stem}.pdf").read_bytes()[:5] == b"%PDF-"
