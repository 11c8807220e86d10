"""The sky: its models and sector tables, the radiance of the visible sky (albedo,
interreflection), the sky-view factors, openness, and the point sources of the
multi-hillshade technique (method.html sections 2 and 7)."""
