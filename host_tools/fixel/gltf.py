"""glTF 2.0 import for the fixel tools: `load(path)` returns a :class:`Model`.

There is one glTF parser in fixel: the C++ importer in host_tools/importer (on tinygltf and
GLM), built into the extension module ``fixel._gltf`` by the package's own build and linked
into the C++ host programs as libfxgltf.a. This module gives its result Python classes, and
first runs fixel.gltf_check on the file (container, schema types and indices by JSON Pointer,
URIs, image sizes), which tinygltf does not.

What the importer guarantees (so that consumers need no checks of their own):

* every accessor, bufferView and buffer range was checked before it was read;
* vertex data is float32 whatever the file stored (normalised integers converted by the glTF
  rules, KHR_mesh_quantization integers converted to their values);
* every index is below its primitive's vertex count, every joint index (with a weight > 0)
  below the joint count of every skin the mesh is drawn with (zero-weight joints are set to
  0), all attributes of a primitive have the same count, node references are in range and
  the node hierarchy is a forest (one parent at most, no cycles);
* images are decoded to RGBA8 (``height x width x 4``, row 0 at the top);
* glTF defaults are applied (TRS, material factors, sampler wrap modes; undefined filters get
  LINEAR / LINEAR_MIPMAP_LINEAR and ``*_defined = False``).

Anything wrong raises :class:`GltfError` whose message is one line naming the problem, e.g.
``accessor 3: bufferView 2 range 0..960 exceeds buffer 0 size 840``. The message does not
contain the file name; ``GltfError.path`` holds it, and ``str(err)`` is the message alone,
so a command prints ``error: {path}: {err}``.

Matrices are numpy float64 ``4 x 4`` arrays indexed ``[row, column]`` (glTF stores them
column-major; ``M @ [x, y, z, 1]`` transforms a point). Quaternions are ``(x, y, z, w)``.
"""

from __future__ import annotations

import os
import re
import urllib.parse
from dataclasses import dataclass, field
from typing import Dict, List, Optional

import numpy as np

from . import gltf_check

try:
    from . import _gltf
except ImportError as exc:  # pragma: no cover - only when the package was not built
    raise ImportError(
        "fixel._gltf (the C++ glTF importer) is not built: run `make bootstrap` "
        "or `pip install -e host_tools`"
    ) from exc

# Primitive modes (glTF values).
POINTS, LINES, LINE_LOOP, LINE_STRIP, TRIANGLES, TRIANGLE_STRIP, TRIANGLE_FAN = range(7)
MODE_NAMES = ("POINTS", "LINES", "LINE_LOOP", "LINE_STRIP", "TRIANGLES", "TRIANGLE_STRIP", "TRIANGLE_FAN")

# Sampler values (OpenGL enums, as glTF stores them).
NEAREST, LINEAR = 9728, 9729
NEAREST_MIPMAP_NEAREST, LINEAR_MIPMAP_NEAREST = 9984, 9985
NEAREST_MIPMAP_LINEAR, LINEAR_MIPMAP_LINEAR = 9986, 9987
CLAMP_TO_EDGE, MIRRORED_REPEAT, REPEAT = 33071, 33648, 10497


class GltfError(ValueError):
    """A glTF file that cannot be imported. ``str(err)`` is one line naming the problem;
    ``err.path`` is the file (``None`` if unknown)."""

    def __init__(self, message: str, path: Optional[str] = None):
        super().__init__(message)
        self.message = message
        self.path = path


@dataclass
class MorphTarget:
    """Per-vertex displacements ``(N, 3)`` float32, or None for an attribute the target lacks.
    Kept as read; the importer does not apply them."""
    positions: Optional[np.ndarray]
    normals: Optional[np.ndarray]
    tangents: Optional[np.ndarray]


@dataclass
class Primitive:
    """One draw of a mesh.

    ``positions`` ``(N, 3)`` float32 is always there; ``normals`` ``(N, 3)``, ``tangents``
    ``(N, 4)``, ``colors`` ``(N, 3|4)`` (0..1), ``joints`` ``(N, 4*S)`` uint16 and ``weights``
    ``(N, 4*S)`` float32 (S = joint sets, usually 1) are None when absent. ``texcoords[k]`` is
    TEXCOORD_k ``(N, 2)`` (or None); ``uv0`` is TEXCOORD_0.
    ``indices`` (uint32) are as declared, or 0..N-1 when the file has none (``indexed`` False).
    ``mode`` is kept (see MODE_NAMES); ``triangles`` ``(T, 3)`` is the primitive as a triangle
    list (strips and fans expanded with glTF's winding rules; empty for points and lines) and
    ``lines`` ``(L, 2)`` the line list of line modes (empty otherwise). ``targets`` are the
    morph targets; ``custom`` maps attributes glTF does not define (``_NAME``) to ``(N, C)``.
    """
    mode: int
    material: int
    vertex_count: int
    positions: np.ndarray
    normals: Optional[np.ndarray]
    tangents: Optional[np.ndarray]
    texcoords: List[Optional[np.ndarray]]
    colors: Optional[np.ndarray]
    joints: Optional[np.ndarray]
    weights: Optional[np.ndarray]
    indices: np.ndarray
    indexed: bool
    triangles: np.ndarray
    lines: np.ndarray
    targets: List[MorphTarget]
    custom: Dict[str, np.ndarray]

    @property
    def uv0(self) -> Optional[np.ndarray]:
        return self.texcoords[0] if self.texcoords else None

    @property
    def mode_name(self) -> str:
        return MODE_NAMES[self.mode]

    @property
    def is_triangles(self) -> bool:
        return self.mode >= TRIANGLES


@dataclass
class Mesh:
    """A glTF mesh: its primitives and default morph ``weights`` (may be empty)."""
    name: str
    primitives: List[Primitive]
    weights: np.ndarray


@dataclass
class TextureRef:
    """A material's texture slot: ``index`` into Model.textures (-1: none), the TEXCOORD set
    and ``scale`` (normal scale / occlusion strength; 1 otherwise)."""
    index: int
    texcoord: int
    scale: float


@dataclass
class Material:
    """glTF material (metallic-roughness); factors are as in the file or the glTF defaults.
    ``alpha_mode`` is OPAQUE, MASK or BLEND; ``unlit`` is KHR_materials_unlit."""
    name: str
    base_color_factor: np.ndarray
    base_color_texture: TextureRef
    metallic_factor: float
    roughness_factor: float
    metallic_roughness_texture: TextureRef
    normal_texture: TextureRef
    occlusion_texture: TextureRef
    emissive_factor: np.ndarray
    emissive_texture: TextureRef
    alpha_mode: str
    alpha_cutoff: float
    double_sided: bool
    unlit: bool


@dataclass
class Sampler:
    """Wrap modes (REPEAT by default) and filters; an undefined filter is LINEAR (mag) or
    LINEAR_MIPMAP_LINEAR (min) with ``*_defined`` False."""
    name: str
    mag_filter: int
    min_filter: int
    mag_filter_defined: bool
    min_filter_defined: bool
    wrap_s: int
    wrap_t: int


@dataclass
class Texture:
    """``source`` indexes Model.images (-1: none); ``sampler`` indexes Model.samplers (-1: the
    default); ``resolved_sampler`` is the effective sampler either way."""
    name: str
    source: int
    sampler: int
    resolved_sampler: Sampler


@dataclass
class Image:
    """A decoded image: ``rgba`` ``(height, width, 4)`` uint8, row 0 at the top."""
    name: str
    uri: str
    mime_type: str
    width: int
    height: int
    rgba: np.ndarray


@dataclass
class Node:
    """A node: ``parent`` (-1 for roots), ``children``, references (-1: none), its transform as
    given (``has_matrix`` says whether ``matrix`` or TRS was in the file) and the resulting
    ``local_matrix`` and ``world_matrix`` (parent's world times local)."""
    name: str
    parent: int
    children: List[int]
    mesh: int
    skin: int
    camera: int
    has_matrix: bool
    matrix: np.ndarray
    translation: np.ndarray
    rotation: np.ndarray
    scale: np.ndarray
    weights: np.ndarray
    local_matrix: np.ndarray
    world_matrix: np.ndarray


@dataclass
class Skin:
    """``joints`` are node indices; ``inverse_bind_matrices`` ``(J, 4, 4)`` (identity when the
    file has none); ``skeleton`` is a node index or -1."""
    name: str
    joints: List[int]
    skeleton: int
    inverse_bind_matrices: np.ndarray


@dataclass
class AnimationChannel:
    """Animates ``path`` (translation, rotation, scale or weights) of node ``target_node``
    with sampler ``sampler`` of the same animation."""
    sampler: int
    target_node: int
    path: str


@dataclass
class AnimationSampler:
    """Keyframes: ``times`` ``(K,)`` seconds; ``values`` ``(K, components)`` for TRS or
    ``(K, elements_per_key)`` for weights (one per morph target); for CUBICSPLINE
    ``in_tangents``/``out_tangents`` have the same shape (None otherwise). ``output`` is the raw
    output accessor, flattened (CUBICSPLINE: in-tangent, value, out-tangent per key)."""
    interpolation: str
    times: np.ndarray
    components: int
    elements_per_key: int
    output: np.ndarray
    values: np.ndarray
    in_tangents: Optional[np.ndarray]
    out_tangents: Optional[np.ndarray]


@dataclass
class Animation:
    """Every channel and sampler of a glTF animation; ``duration`` is the last key time."""
    name: str
    channels: List[AnimationChannel]
    samplers: List[AnimationSampler]
    duration: float


@dataclass
class Camera:
    """``type`` perspective (yfov, aspect_ratio 0 if not given, zfar 0 = infinite) or
    orthographic (xmag, ymag)."""
    name: str
    type: str
    aspect_ratio: float
    yfov: float
    xmag: float
    ymag: float
    znear: float
    zfar: float


@dataclass
class Model:
    """An imported glTF file. ``scene_roots`` are the root nodes of the default scene (every
    parentless node when the file has no scene). ``notes`` lists what was read but not
    applied (morph targets, optional extensions, unknown attributes), one line each."""
    path: str
    generator: str
    extensions_used: List[str]
    extensions_required: List[str]
    meshes: List[Mesh]
    materials: List[Material]
    textures: List[Texture]
    images: List[Image]
    samplers: List[Sampler]
    nodes: List[Node]
    skins: List[Skin]
    animations: List[Animation]
    cameras: List[Camera]
    scene: int
    scene_roots: List[int]
    notes: List[str] = field(default_factory=list)
    json: dict = field(default_factory=dict, repr=False)

    @property
    def primitives(self) -> List[Primitive]:
        """Every primitive of every mesh, in order."""
        return [p for m in self.meshes for p in m.primitives]

    @property
    def triangle_count(self) -> int:
        """Triangles of all meshes as stored (each mesh once, not per node instance)."""
        return sum(len(p.triangles) for p in self.primitives)

    @property
    def vertex_count(self) -> int:
        return sum(p.vertex_count for p in self.primitives)

    @property
    def joint_count(self) -> int:
        return sum(len(s.joints) for s in self.skins)

    def image_label(self, image: int) -> Optional[str]:
        """The name of an image for tools: its glTF name, else the name of the first texture
        that uses it, else its file name (external URIs); None when there is none."""
        im = self.images[image]
        name = im.name or next((t.name for t in self.textures if t.source == image and t.name), "")
        if not name and im.uri and not im.uri.startswith("data:"):
            name = urllib.parse.unquote(im.uri.rsplit("/", 1)[-1])
        return name or None

    def scene_nodes(self) -> List[int]:
        """Nodes of the default scene, parents before children (depth first from the roots)."""
        order, stack = [], list(reversed(self.scene_roots))
        while stack:
            i = stack.pop()
            order.append(i)
            stack.extend(reversed(self.nodes[i].children))
        return order

    def mesh_instances(self) -> List["MeshInstance"]:
        """Every mesh drawn by the default scene, with its node's world matrix and skin."""
        return [MeshInstance(node=i, mesh=self.nodes[i].mesh, skin=self.nodes[i].skin,
                             world_matrix=self.nodes[i].world_matrix)
                for i in self.scene_nodes() if self.nodes[i].mesh >= 0]


@dataclass
class MeshInstance:
    """A mesh placed by a node of the scene (see Model.mesh_instances)."""
    node: int
    mesh: int
    skin: int
    world_matrix: np.ndarray


def _texref(d) -> TextureRef:
    return TextureRef(**d)


def _primitive(d) -> Primitive:
    d = dict(d)
    d["targets"] = [MorphTarget(**t) for t in d["targets"]]
    return Primitive(**d)


def _material(d) -> Material:
    d = dict(d)
    for k in ("base_color_texture", "metallic_roughness_texture", "normal_texture",
              "occlusion_texture", "emissive_texture"):
        d[k] = _texref(d[k])
    return Material(**d)


def _animation(d) -> Animation:
    return Animation(name=d["name"], duration=d["duration"],
                     channels=[AnimationChannel(**c) for c in d["channels"]],
                     samplers=[AnimationSampler(**s) for s in d["samplers"]])


def supported_extensions() -> List[str]:
    """Required extensions the importer accepts; any other required one is a GltfError."""
    return list(_gltf.supported_extensions())


def load(path, allow_external_uris: bool = False,
         max_image_pixels: int = gltf_check.DEFAULT_MAX_IMAGE_PIXELS) -> Model:
    """Imports a .gltf (external or data-URI buffers) or .glb file (detected from its bytes).

    Before the importer runs, gltf_check checks the container, the schema's JSON types and
    index ranges, the URIs (relative ones inside the model's folder unless
    ``allow_external_uris``) and image sizes (at most ``max_image_pixels``, read from the
    PNG/JPEG header). Raises GltfError (one-line message, ``.path`` set) for anything malformed
    or unsupported, and OSError is never raised for a missing file: that is a GltfError too.
    ``Model.json`` is the file's JSON document (for what the Model does not carry).
    """
    path = os.fspath(path)
    try:
        with open(path, "rb") as fh:
            data = fh.read()
    except OSError as exc:
        raise GltfError(f"cannot open {path} ({exc.strerror or exc})", path) from None
    if not data:
        raise GltfError("file is empty", path)
    try:
        prep = gltf_check.prepare(path, data, allow_external_uris, max_image_pixels)
        d = _gltf.load_memory(prep.data, os.path.dirname(os.path.abspath(path)))
    except (gltf_check.CheckError, _gltf.GltfError) as exc:
        msg = str(exc)
        # The header was sound (gltf_check read it), so what tinygltf cannot decode is damaged.
        stb = re.search(r"STB cannot decode image data for image\[(\d+)\]", msg)
        if stb:
            msg = f"/images/{stb.group(1)}: image {stb.group(1)}: corrupt image data (cannot decode)"
        elif "could not be loaded or decoded" in msg:
            msg = msg.replace("could not be loaded or decoded", "corrupt image data (cannot decode)")
        raise GltfError(msg, path) from None
    model = Model(
        path=path,
        generator=d["generator"],
        extensions_used=list(d["extensions_used"]),
        extensions_required=list(d["extensions_required"]),
        meshes=[Mesh(name=m["name"], weights=m["weights"],
                     primitives=[_primitive(p) for p in m["primitives"]]) for m in d["meshes"]],
        materials=[_material(m) for m in d["materials"]],
        textures=[Texture(name=t["name"], source=t["source"], sampler=t["sampler"],
                          resolved_sampler=Sampler(**t["resolved_sampler"])) for t in d["textures"]],
        images=[Image(**i) for i in d["images"]],
        samplers=[Sampler(**s) for s in d["samplers"]],
        nodes=[Node(**n) for n in d["nodes"]],
        skins=[Skin(**s) for s in d["skins"]],
        animations=[_animation(a) for a in d["animations"]],
        cameras=[Camera(**c) for c in d["cameras"]],
        scene=d["scene"],
        scene_roots=list(d["scene_roots"]),
        notes=list(d["notes"]),
        json=prep.doc,
    )
    for im, src in zip(model.images, prep.doc.get("images", [])):
        im.uri = src.get("uri", "")  # as in the file (the importer was given it inline)
    return model
