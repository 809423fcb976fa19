"""Cavitation detection from vibro-acoustic and pressure measurements (thesis Chapter 4).

:mod:`~gearpump.detection.synthetic` is the synthetic campaign: the physically motivated
signal model of a gear pump swept in speed into cavitation, with its signal sources in
:mod:`~gearpump.detection.synthetic_sources` (docs/_synthetic_campaign_model.md). The package
imports nothing on its own: import the modules.
"""
