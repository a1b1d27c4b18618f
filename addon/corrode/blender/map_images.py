"""A run's texel maps as packed float images on the object (Object.corrode.maps_<kind>), four
channels to an RGBA image "Corrode Maps <object> <kind>", each image naming its channels in its
corrode_channels property, so the bake (bake_geometry.read_texel_maps) reads whichever model
wrote them. A run replaces the images of the one before; forget() removes them.
"""

import numpy as np

from . import naming

KINDS = ("loss", "oxides", "surface", "color")  # the Object.corrode.maps_<kind> pointers


def forget(bpy, obj):
    """Remove the texel map images of an earlier run."""
    for kind in KINDS:
        image = getattr(obj.corrode, "maps_" + kind, None)
        setattr(obj.corrode, "maps_" + kind, None)
        if image is not None and image.users == 0:
            bpy.data.images.remove(image)


def check(maps, layout):
    """Raises ValueError unless `maps` holds the layout's first channel and one (H, W) shape."""
    shapes = {np.shape(maps[c]) for _, channels in layout for c in channels if c in maps}
    if layout[0][1][0] not in maps or len(shapes) != 1 or len(next(iter(shapes))) != 2:
        raise ValueError(f"the texel maps have shapes {sorted(shapes)}, expected one (H, W)")


def write(bpy, obj, maps, layout):
    """The maps as packed float images of `layout` ((kind, (channel | None,) * 4), ...),
    replacing those of an earlier run; returns the images."""
    forget(bpy, obj)
    images = []
    for kind, channels in layout:
        name = naming.map_image_name(obj.name, kind)
        old = bpy.data.images.get(name)
        if old is not None:
            bpy.data.images.remove(old)
        height, width = np.shape(maps[channels[0]])
        rgba = np.zeros((height, width, 4), dtype=np.float32)
        for i, channel in enumerate(channels):
            if channel is not None and channel in maps:
                rgba[..., i] = maps[channel]
        image = bpy.data.images.new(name, width, height, alpha=True, float_buffer=True)
        # Colour space and alpha mode first: changing them later discards the pixels.
        image.colorspace_settings.name = 'Non-Color'
        image.alpha_mode = 'CHANNEL_PACKED'
        image.pixels.foreach_set(rgba.reshape(-1))  # row 0 is the bottom, as in the maps
        image.file_format = 'OPEN_EXR'  # packed as float EXR, so no value is rounded
        image.pack()
        image["corrode_channels"] = ",".join(c or "" for c in channels)
        setattr(obj.corrode, "maps_" + kind, image)
        images.append(image)
    return images


def read(obj):
    """{channel: float32 (H, W)} of the object's map images (row 0 at the bottom), by the channel
    names each image holds; {} when the object has none."""
    maps = {}
    for kind in KINDS:
        image = getattr(obj.corrode, "maps_" + kind, None)
        if image is None:
            continue
        width, height = image.size
        if width == 0 or height == 0:
            continue
        pixels = np.empty(width * height * 4, dtype=np.float32)
        image.pixels.foreach_get(pixels)
        pixels = pixels.reshape(height, width, 4)
        for i, channel in enumerate(str(image.get("corrode_channels", "")).split(",")[:4]):
            if channel:
                maps[channel] = np.ascontiguousarray(pixels[..., i])
    return maps
