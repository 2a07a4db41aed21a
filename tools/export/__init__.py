"""export: a run's logs in other formats (mcap: MCAP with JSON-schema messages, for Foxglove)."""
