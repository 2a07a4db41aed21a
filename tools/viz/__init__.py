"""viz: the run in 3D (Meshcat): static export scene.html, live mode, headless screenshots."""
