"""Measurement campaigns (issue 13): the manifest, and streamed readers and writers of signals.

Part of the config layer (the edge): :func:`load_campaign` turns a TOML manifest with units
into a frozen :class:`CampaignInput` of SI floats and absolute paths; :func:`open_signal`
streams a run file (WAV, CSV, HDF5, TDMS, UFF) in blocks; :func:`write_signal` and
:func:`write_manifest` write them (the synthetic campaign generator uses them).
"""

from gearpump.campaign.manifest import (
    CHANNEL_KINDS,
    CHANNEL_UNITS,
    CampaignInput,
    ChannelInput,
    RunInput,
    campaign_from_dict,
    load_campaign,
)
from gearpump.campaign.readers import SUFFIXES, SignalFile, check_columns, open_signal
from gearpump.campaign.writers import write_manifest, write_signal

__all__ = [
    "CHANNEL_KINDS",
    "CHANNEL_UNITS",
    "SUFFIXES",
    "CampaignInput",
    "ChannelInput",
    "RunInput",
    "SignalFile",
    "campaign_from_dict",
    "check_columns",
    "load_campaign",
    "open_signal",
    "write_manifest",
    "write_signal",
]
