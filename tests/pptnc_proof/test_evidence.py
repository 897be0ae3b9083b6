"""The evidence vocabulary: every word explained, the combination and exit rules, each old vocabulary mapped."""

import json

import pytest

from pptnc_proof import evidence
from pptnc_proof.evidence import Method, System, Verdict


@pytest.mark.parametrize("word", list(Method) + list(Verdict))
def test_every_word_says_what_it_establishes_and_what_not(word):
    """One sentence each way, distinct from each other (no word left undocumented)."""
    assert word.establishes.endswith(".") and word.does_not.endswith(".")
    assert word.establishes != word.does_not and len(word.establishes) > 20


def test_the_words_are_their_own_json_strings():
    """StrEnum values serialise as the plain strings the outputs always used."""
    assert json.dumps({"v": Verdict.NOT_FALSIFIED, "m": Method.SMT}) == '{"v": "not-falsified", "m": "smt"}'
    assert f"{Verdict.CANNOT_TELL}" == "cannot-tell" and Verdict("proved") == "proved"
    assert [v.value for v in Verdict] == ["proved", "refuted", "unknown", "holds", "fails", "not-falsified",
                                          "cannot-tell", "assumed"]
    assert [m.value for m in Method] == ["identity", "lemma", "symbolic", "smt", "certified", "chain", "sampled",
                                         "simulated", "assumed"]


def test_only_the_methods_about_every_state_cover_every_state():
    """sampled, simulated and assumed never stand for all states."""
    assert {m for m in Method if not m.for_all_states} == {Method.SAMPLED, Method.SIMULATED, Method.ASSUMED}


def test_unknown_and_cannot_tell_never_pass():
    """The exit rule: a give-up or an undecided result is not a pass; each negative verdict fails."""
    assert evidence.PASSING == {Verdict.PROVED, Verdict.HOLDS, Verdict.NOT_FALSIFIED, Verdict.ASSUMED}
    for bad in ("unknown", "cannot-tell", "refuted", "fails"):
        assert evidence.exit_code(["proved", bad, "assumed"]) == 1
        assert not Verdict(bad).passing
    assert evidence.exit_code(["proved", "assumed", "holds", "not-falsified"]) == 0
    assert {v for v in Verdict if v.negative} == {Verdict.REFUTED, Verdict.FAILS}


@pytest.mark.parametrize("parts, expected", [
    (["proved", "proved"], "proved"),
    (["proved", "assumed"], "proved"),
    (["assumed", "assumed"], "assumed"),
    (["proved", "unknown"], "unknown"),
    (["unknown", "refuted", "proved"], "refuted"),
    (["holds", "fails"], "fails"),
    (["fails", "refuted"], "refuted"),
    (["proved", "holds"], "holds"),
    (["holds", "not-falsified"], "not-falsified"),
    (["not-falsified", "cannot-tell"], "cannot-tell"),
    (["cannot-tell", "unknown"], "unknown"),
    ([], "unknown"),
])
def test_a_conjunction_is_as_weak_as_its_weakest_part(parts, expected):
    """combine() never lets a stronger word stand for a weaker part."""
    assert evidence.combine(parts) == expected


def test_an_unknown_word_is_an_error_not_a_pass():
    """Words outside the vocabulary are rejected, in every mapping."""
    with pytest.raises(ValueError):
        Verdict("valid")
    with pytest.raises(ValueError, match="audit step status"):
        evidence.step_verdict("ok")
    with pytest.raises(ValueError, match="checker level status"):
        evidence.level_verdict("passed")
    with pytest.raises(ValueError, match="finding severity"):
        evidence.finding_verdict("error")
    with pytest.raises(ValueError):
        evidence.lemma_evidence("chain", True)


def test_the_audit_and_checker_words_map_once():
    """holds-loose still holds (its looseness is a separate flag); coverage's gap cannot tell."""
    assert evidence.step_verdict("holds") == evidence.step_verdict("holds-loose") == Verdict.HOLDS
    assert evidence.step_verdict("fails") == Verdict.FAILS
    assert evidence.level_verdict("hold") == evidence.level_verdict("covered") == Verdict.HOLDS
    assert evidence.level_verdict("violated") == evidence.level_verdict("counterexample") == Verdict.FAILS
    assert evidence.level_verdict("not covered") == Verdict.CANNOT_TELL
    assert evidence.level_verdict("no counterexample") == Verdict.NOT_FALSIFIED
    assert evidence.level_verdict("not run") is None and evidence.level_verdict("not simulated") is None
    assert evidence.finding_verdict("violation") == Verdict.FAILS
    assert evidence.finding_verdict("gap") == Verdict.CANNOT_TELL
    assert evidence.finding_verdict("warning") is None and evidence.finding_verdict("info") is None


def test_the_lemma_verifier_maps_at_its_boundary():
    """A sampled lemma check that passes only holds; one for all states is proved; any failure fails."""
    from lemmas.base import METHODS

    for method in METHODS:
        m, v = evidence.lemma_evidence(method, True)
        assert m == method and v == (Verdict.HOLDS if method == "sampled" else Verdict.PROVED)
        assert evidence.lemma_evidence(method, False) == (m, Verdict.FAILS)


def test_the_provers_words_are_the_vocabulary():
    """theory.proof's verdicts and methods are Verdict and Method members, and its Obligation stores them."""
    from pptnc_proof.theory.proof.obligation import METHODS, VERDICTS, Obligation

    assert all(isinstance(v, Verdict) for v in VERDICTS) and all(isinstance(m, Method) for m in METHODS)
    ob = Obligation(id="x", equation="(43)", statement="", latex="", method="smt", verdict="unknown")
    assert ob.verdict is Verdict.UNKNOWN and ob.method is Method.SMT and not ob.proved
    with pytest.raises(ValueError):
        Obligation(id="x", equation="(43)", statement="", latex="", method="sampled", verdict="proved")
    with pytest.raises(ValueError):
        Obligation(id="x", equation="(43)", statement="", latex="", method="smt", verdict="holds")


def test_a_system_names_the_law_or_the_implementation():
    """The words every output prints, for each kind of system."""
    assert str(System.law(2e-5, checked_against=1e-5)) == \
        "the law (continuous, converged at h = 2e-05 s, checked against 1e-05 s)"
    assert str(System.law(2e-4)) == "the law (continuous, RK4 at h = 0.0002 s)"
    assert str(System.law(2e-5, 1e-5, not_converged=3, starts=7)) == \
        "the law (continuous, RK4 at h = 2e-05 s; 3 of 7 starts not converged against 1e-05 s)"
    assert str(System.implementation(0.005, "implicit")) == "the 5 ms implementation, scheme implicit"
    assert str(System.implementation(0.001, "eta=implicit,sigma=held")) == \
        "the 1 ms implementation, scheme eta=implicit,sigma=held"
    assert str(System.implementation(0.002, controller="PID")) == "PID, digital at 2 ms"
    data = System.implementation(0.005, "held").as_dict()
    assert data == {"kind": "implementation", "step": 0.005, "checked_against": None, "scheme": "held",
                    "text": "the 5 ms implementation, scheme held"}


def test_a_system_rejects_what_is_not_one():
    """An unknown kind or a non-positive step is an error."""
    with pytest.raises(ValueError, match="kind"):
        System("plant", 0.005)
    with pytest.raises(ValueError, match="step"):
        System.implementation(0.0, "held")


def test_the_attribution_words_map_to_the_claim_that_the_outcome_is_the_laws():
    """agree and law: the outcome is the law's (holds); discretization and 'implementation settles, law does not':
    it is not (fails); cannot tell stays cannot-tell, never a pass; settles attributes nothing; an unknown word is an
    error naming the vocabulary."""
    A = evidence.AttributionVerdict
    assert [evidence.attribution_verdict(a) for a in A] == [None, Verdict.HOLDS, Verdict.FAILS, Verdict.HOLDS,
                                                            Verdict.FAILS, Verdict.CANNOT_TELL]
    assert not evidence.attribution_verdict("cannot tell").passing
    assert json.dumps([A.DISCRETIZATION, A.CANNOT_TELL]) == '["discretization", "cannot tell"]'
    assert all(a.meaning.endswith(".") for a in A)
    with pytest.raises(ValueError, match="unknown attribution 'the law'.*'discretization'"):
        evidence.attribution_verdict("the law")
