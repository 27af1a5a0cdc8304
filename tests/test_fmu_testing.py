"""The FMU tests' shared build: one build per folder, also across processes, never half an FMU."""

import subprocess
import sys
import textwrap

# Two processes ask for the same FMU in the same folder at once; the build (replaced by a slow fake
# that writes a marker file) must run once, and both must get the finished file.
CHILD = textwrap.dedent("""
    import sys, time
    from pathlib import Path
    import ldvm_cosim.fmu.build as build

    def fake_build(dest, **kw):
        with open(Path(sys.argv[1]).parent / "calls.txt", "a") as f:
            f.write("built\\n")
        time.sleep(1.0)
        Path(dest).write_bytes(b"complete")
        return Path(dest)

    build.build_fmu = fake_build
    from ldvm_cosim.fmu.testing import built_fmu
    path = built_fmu(sys.argv[1])
    print(path.read_bytes().decode(), path)
""")


def test_two_processes_share_one_build(tmp_path):
    folder = tmp_path / "fmus"
    procs = [subprocess.Popen([sys.executable, "-c", CHILD, str(folder)], stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE, text=True) for _ in range(2)]
    outs = [p.communicate(timeout=120) for p in procs]
    assert all(p.returncode == 0 for p in procs), [o[1] for o in outs]
    assert (tmp_path / "calls.txt").read_text() == "built\n"  # built once
    paths = {o[0].split()[1] for o in outs}
    assert len(paths) == 1 and all(o[0].startswith("complete") for o in outs)
    assert [p.name for p in (folder / "bundled").iterdir() if p.name.startswith(".building-")] == []
