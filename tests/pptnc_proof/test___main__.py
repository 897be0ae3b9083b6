"""``python -m pptnc_proof`` is the ``pptnc`` command."""

import subprocess
import sys

from pptnc_proof import __version__


def test_python_dash_m_runs_the_cli():
    """``python -m pptnc_proof --version`` prints the version and exits 0; an unknown command exits 2."""
    ok = subprocess.run([sys.executable, "-m", "pptnc_proof", "--version"], capture_output=True, text=True)
    assert ok.returncode == 0 and ok.stdout.strip() == f"pptnc-proof {__version__}"
    bad = subprocess.run([sys.executable, "-m", "pptnc_proof", "no-such-command"], capture_output=True, text=True)
    assert bad.returncode == 2
