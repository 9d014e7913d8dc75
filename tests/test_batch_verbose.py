"""A batch's records carry each file's warnings, in full under --verbose (the missing meshes of a
URDF one line each), as the single-file command prints them."""
import subprocess
import sys

from mobility.parallel import batch

MISSING = ("<robot name='r'><link name='a'><collision><geometry><mesh filename='gone_{k}.stl'/></geometry>"
           "</collision><collision><geometry><box size='1 1 1'/></geometry></collision></link>"
           "<link name='b'><collision><geometry><mesh filename='gone_b.stl'/></geometry></collision></link>"
           "<joint name='j' type='revolute'><parent link='a'/><child link='b'/><axis xyz='0 0 1'/></joint></robot>")


def _folder(tmp_path):
    for k in (1, 2):
        (tmp_path / f"r{k}.urdf").write_text(MISSING.format(k=k))
    return tmp_path


def test_records_hold_the_summary_and_with_verbose_each_mesh(tmp_path):
    d = _folder(tmp_path)
    quiet = batch([d], client="inline", file_time_limit=0)
    loud = batch([d], client="inline", file_time_limit=0, verbose=True)
    for q, v, k in zip(quiet, loud, (1, 2)):
        assert q["ok"] and v["ok"] and q["mobility"] == 1
        assert len(q["warnings"]) == 1 and "2 collision meshes left out" in q["warnings"][0]
        each = v["warnings"][1:]
        assert v["warnings"][0].startswith(q["warnings"][0].split(" (--verbose")[0])
        assert len(each) == 2
        assert any(f"mesh 'gone_{k}.stl' not found; left out, the link keeps a box" in w for w in each)
        assert any("mesh 'gone_b.stl' not found; left out, the link keeps no collision shape" in w for w in each)


def test_the_command_prints_them_with_global_verbose(tmp_path):
    d = _folder(tmp_path)
    run = [sys.executable, "-m", "mobility", "--verbose", "batch", str(d), "--workers", "1"]
    p = subprocess.run(run, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    lines = [ln for ln in p.stderr.splitlines() if ln.startswith("mobility: warning: ")]
    assert len(lines) == 6 and sum("not found; left out" in ln for ln in lines) == 4
