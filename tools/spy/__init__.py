"""spy: every LCM channel with its rate, count and last decoded message (docs/DESIGN.md §10).

    python -m spy [--log FILE | --lcm-url URL] [--once] [--json] [--pause] ...

Needs tools/ and the generated LCM Python types ($(BUILD)/lcmtypes/python) on PYTHONPATH.
"""
