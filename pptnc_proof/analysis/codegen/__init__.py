"""C99 code generation of the digital PPTNC controller, and software in the loop.

- :mod:`~pptnc_proof.analysis.codegen.printer` — the law's formulas as C functions, printed from the
  sympy law (:mod:`pptnc_proof.theory.law`);
- :mod:`~pptnc_proof.analysis.codegen.generate` — the header and source of a scenario's digital
  implementation, with its runtime monitor (``pptnc codegen``);
- :mod:`~pptnc_proof.analysis.codegen.sil` — the generated code compiled by ``cc`` and run inside the
  simulator (``pptnc simulate --controller c``, ``pptnc check --controller c``).
"""

__all__ = []
