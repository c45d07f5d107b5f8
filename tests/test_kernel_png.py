"""The kernel renderer's PNG encoder (piezoavc.live.kernel._png, _PngEncoder) against independent decoders (Pillow, zlib)."""

import io
import zlib

import numpy as np
import pytest

from piezoavc.live.kernel import _adler32_combine, _png, _PngEncoder

PIL = pytest.importorskip("PIL.Image")


def _decoded(data: bytes) -> np.ndarray:
    image = PIL.open(io.BytesIO(data))
    assert image.format == "PNG" and image.mode == "RGB"
    return np.asarray(image)


@pytest.mark.parametrize("shape", [(1, 1), (1, 7), (5, 1), (37, 53)])
def test_random_pixels_decode_exactly(shape):
    # random bytes: every difference of the Sub filter wraps modulo 256 somewhere
    rgba = np.random.default_rng(sum(shape)).integers(0, 256, size=(*shape, 4), dtype=np.uint8)
    np.testing.assert_array_equal(_decoded(_png(rgba)), rgba[:, :, :3])


def test_a_live_figure_image_is_its_canvas():
    pytest.importorskip("matplotlib")
    from piezoavc import live
    from piezoavc.live.kernel import KernelFigure

    kernel = KernelFigure(live.stack_figure())
    data = kernel.png()
    canvas = np.asarray(kernel.canvas.buffer_rgba())
    assert (canvas[:, :, 3] == 255).all(), "the canvas is opaque: dropping alpha loses nothing"
    np.testing.assert_array_equal(_decoded(data), canvas[:, :, :3])
    width, height = kernel.canvas.get_width_height()
    assert _decoded(data).shape == (height, width, 3)


def _chunks(data: bytes) -> dict[bytes, bytes]:
    """The chunks of a PNG by tag, each CRC checked (zlib's crc32, as the PNG specification defines it)."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    chunks, at = {}, 8
    while at < len(data):
        length = int.from_bytes(data[at : at + 4], "big")
        tag, body = data[at + 4 : at + 8], data[at + 8 : at + 8 + length]
        assert int.from_bytes(data[at + 8 + length : at + 12 + length], "big") == zlib.crc32(tag + body)
        chunks[tag] = body
        at += 12 + length
    return chunks


def test_the_zlib_stream_of_the_bands_is_one_valid_stream():
    # zlib.decompress checks the stream's Adler-32, which the encoder combines from its bands'
    rgba = np.random.default_rng(7).integers(0, 256, size=(3 * _PngEncoder.BAND + 5, 11, 4), dtype=np.uint8)
    rgba[:, :, 3] = 255
    raw = zlib.decompress(_chunks(_png(rgba))[b"IDAT"])
    rows = np.frombuffer(raw, dtype=np.uint8).reshape(rgba.shape[0], 1 + 3 * rgba.shape[1])
    assert (rows[:, 0] == 0).all()
    np.testing.assert_array_equal(rows[:, 1:].reshape(rgba.shape[0], rgba.shape[1], 3), rgba[:, :, :3])


@pytest.mark.parametrize("seed", range(20))
def test_adler32_combine_is_the_adler32_of_the_joined_bytes(seed):
    rng = np.random.default_rng(seed)
    first = rng.integers(0, 256, size=int(rng.integers(0, 300)), dtype=np.uint8).tobytes()
    second = rng.integers(0, 256, size=int(rng.choice([0, 1, 65520, 65521, 65522, 200_003])), dtype=np.uint8).tobytes()
    assert _adler32_combine(zlib.adler32(first), zlib.adler32(second), len(second)) == zlib.adler32(first + second)


def test_cached_bands_give_the_image_of_a_fresh_encoding():
    # successive frames that change some bands, all bands, none, and the size: each PNG is
    # byte for byte the one encoded without a cache, and decodes to the frame
    rng = np.random.default_rng(3)
    frame = np.full((5 * _PngEncoder.BAND + 3, 23, 4), 255, dtype=np.uint8)
    encoder = _PngEncoder()
    frames = []
    for step in range(8):
        frame = frame.copy()
        if step in (1, 2):
            frame[rng.integers(0, frame.shape[0]), rng.integers(0, frame.shape[1]), :3] = rng.integers(0, 256, 3)
        elif step == 3:
            frame[:, :, :3] = rng.integers(0, 256, size=(*frame.shape[:2], 3))
        elif step == 5:
            frame = frame[:-4].copy()  # another size: nothing cached applies
        elif step == 6:
            frame[-1, -1, 0] ^= 1  # the last, partial band only
        frames.append(frame)
    for frame in frames:
        data = encoder.encode(frame)
        assert data == _png(frame)
        np.testing.assert_array_equal(_decoded(data), frame[:, :, :3])


def test_moves_of_a_live_figure_show_their_canvas():
    # the figure's own encoder (bands cached across moves) against Pillow and a fresh encoding
    pytest.importorskip("matplotlib")
    from piezoavc import live
    from piezoavc.live.kernel import KernelFigure

    kernel = KernelFigure(live.active_figure())
    parameter = kernel.declaration.parameters[0]
    for value in np.linspace(parameter.low, parameter.high, 6):
        kernel.update(**{parameter.name: float(value)})
        data = kernel.png()
        canvas = np.asarray(kernel.canvas.buffer_rgba())
        np.testing.assert_array_equal(_decoded(data), canvas[:, :, :3])
        assert data == _png(canvas)


@pytest.mark.parametrize("shape", [(0, 3, 4), (3, 0, 4), (2, 2, 3), (4, 4)])
def test_bad_shapes_are_refused(shape):
    with pytest.raises(ValueError, match="rgba"):
        _png(np.zeros(shape, dtype=np.uint8))


def test_the_widget_shows_the_png_as_a_data_url():
    pytest.importorskip("ipywidgets")
    import base64

    from piezoavc import live
    from piezoavc.live.kernel import KernelFigure, _data_url

    kernel = KernelFigure(live.active_figure())
    image = kernel.widget().children[1]
    assert image is kernel._image and image.format == "url"
    value = bytes(image.value)
    prefix = b"data:image/png;base64,"
    assert value.startswith(prefix) and value.isascii()
    data = base64.b64decode(value[len(prefix) :], validate=True)
    # the URL's image decodes to the canvas, pixel for pixel
    np.testing.assert_array_equal(_decoded(data), np.asarray(kernel.canvas.buffer_rgba())[:, :, :3])
    first = kernel.declaration.parameters[0]
    kernel.update(**{first.name: first.high})
    assert bytes(image.value) != value and bytes(image.value) == _data_url(kernel.png())
    with pytest.raises(ValueError, match="png"):
        _data_url(b"GIF89a")
