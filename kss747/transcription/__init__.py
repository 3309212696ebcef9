"""The 1975 report's listings and our transcriptions of them (docs/sources.md#transcriptions).

``appendix_b`` reads what Appendix B and Table 2 print out of the report's OCR text (kept in a
checkout of the repository, ``appendix_b.SEED``); ``errata`` assembles ``asm/MAINMN1.asm``,
``asm/MAINMN2.asm`` and ``asm/MOTXREF.asm`` and holds every printed item against them, each
difference explained by a row of ``asm/ERRATA.md``. The command line is
``tools/appendix_b.py``. Knowledge of the report lives here, not in the machine library
``sigma2``.
"""
