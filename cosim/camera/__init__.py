"""The Host's front camera: its model, ground raster, cars and appearance (cosim.render draws)."""
