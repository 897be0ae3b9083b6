"""The proof package's public names."""

import pptnc_proof.theory.proof as proof


def test_public_api():
    """prove, its report, settings and the two sentences on what "proved" means are exported."""
    for name in ("prove", "ProofReport", "ProofSetting", "ProofSymbols", "ProofConstants", "Options", "Obligation"):
        assert hasattr(proof, name)
    assert "every state" in proof.PROVED_MEANS and "assumed" in proof.PROVED_MEANS
