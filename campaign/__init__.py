"""The safety campaign of issue 13: seeded closed-loop episodes of the firmware core, judged by
oracles O1-O7 on independent ground truth (build/bin/fwcampaign), run as seed chunks on Dask.

    from campaign.runner import run
    episodes, digest = run(range(0, 300), settings={"safety.r_stop_m": "0.3"})
"""
