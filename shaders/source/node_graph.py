"""Writing a node-group definition (the JSON of addon/corrode/materials/node_builder.py) as
formulas: values combine with + - * / and a few functions, each step becoming a Math, Vector Math,
Map Range or Noise Texture node. Only nodes that core/appearance/look_graph.h evaluates are made,
with every input they read written out, so Blender and the interpreter compute the same thing.

    g = Graph("Example", "what it does")
    p = g.input("Position", VECTOR)
    a = g.input("A", FLOAT, 0.5)
    g.output("Out", FLOAT, clamp01(a * 2 + g.noise(p, 3.0, 2, 0.5) - 0.5))
    definition = g.definition()

Python numbers fold into constants; no bpy needed.
"""

FLOAT, VECTOR, COLOR = "NodeSocketFloat", "NodeSocketVector", "NodeSocketColor"


class Value:
    """One node output (or a group input) of the graph being written."""

    def __init__(self, graph, node, output, vector):
        self.graph, self.node, self.output, self.vector = graph, node, output, vector

    # float and vector arithmetic; a vector times a float is a Scale
    def __add__(self, other):
        return self.graph.binary("ADD", self, other)

    def __radd__(self, other):
        return self.graph.binary("ADD", other, self)

    def __sub__(self, other):
        return self.graph.binary("SUBTRACT", self, other)

    def __rsub__(self, other):
        return self.graph.binary("SUBTRACT", other, self)

    def __mul__(self, other):
        return self.graph.binary("MULTIPLY", self, other)

    def __rmul__(self, other):
        return self.graph.binary("MULTIPLY", other, self)

    def __truediv__(self, other):
        return self.graph.binary("DIVIDE", self, other)

    def __rtruediv__(self, other):
        return self.graph.binary("DIVIDE", other, self)

    def __neg__(self):
        return self.graph.binary("MULTIPLY", self, -1.0)

    def __gt__(self, other):
        return self.graph.math("GREATER_THAN", self, other)

    def __lt__(self, other):
        return self.graph.math("LESS_THAN", self, other)


def _is_vector(x):
    return isinstance(x, Value) and x.vector or isinstance(x, (tuple, list))


class Graph:
    """A node group under construction; definition() gives its JSON-ready dict."""

    def __init__(self, name, description, version=1):
        self.name, self.description, self.version = name, description, version
        self.inputs, self.outputs, self.nodes, self.links = [], [], [], []
        self._depth = {}
        self._ids = {}
        self._input_node = {"id": "group_input", "type": "NodeGroupInput"}

    # --- interface ------------------------------------------------------------------------------

    def input(self, name, kind, default=0.0, minimum=None, maximum=None, description=None):
        spec = {"name": name, "type": kind}
        if kind == COLOR:
            spec["default"] = list(default) + [1.0] if len(default) == 3 else list(default)
        elif kind == VECTOR:
            spec["default"] = list(default) if isinstance(default, (tuple, list)) else [default] * 3
        else:
            spec["default"] = float(default)
        if minimum is not None:
            spec["min"] = float(minimum)
        if maximum is not None:
            spec["max"] = float(maximum)
        if description:
            spec["description"] = description
        self.inputs.append(spec)
        return Value(self, "group_input", name, kind != FLOAT)

    def output(self, name, kind, value, description=None):
        spec = {"name": name, "type": kind}
        if description:
            spec["description"] = description
        self.outputs.append(spec)
        if isinstance(value, Value):
            self.links.append({"from": value.node, "output": value.output, "to": "group_output", "input": name})
        else:
            raise ValueError(f"output '{name}' must come from a node, not the constant {value!r}")

    # --- nodes --------------------------------------------------------------------------------------

    def _node(self, kind, label, properties, operands, defaults=None):
        """A node of `kind` whose inputs are `operands` {socket: Value or constant}."""
        base = (label or properties.get("operation", kind)).lower().replace(" ", "_").replace("-", "_")
        count = self._ids.get(base, 0)
        self._ids[base] = count + 1
        node_id = base if count == 0 else f"{base}_{count}"
        inputs = dict(defaults or {})
        depth = 0
        for socket, operand in operands.items():
            if isinstance(operand, Value):
                self.links.append({"from": operand.node, "output": operand.output, "to": node_id, "input": socket})
                depth = max(depth, self._depth.get(operand.node, 0) + 1)
            else:
                inputs[socket] = list(operand) if isinstance(operand, (tuple, list)) else float(operand)
        spec = {"id": node_id, "type": kind}
        if label:
            spec["label"] = label
        spec["properties"] = properties
        if inputs:
            spec["inputs"] = inputs
        self.nodes.append(spec)
        self._depth[node_id] = depth
        return node_id

    def math(self, operation, a, b=0.0, c=0.0, clamp=False, label=None):
        node = self._node("ShaderNodeMath", label, {"operation": operation, "use_clamp": clamp},
                          {"Value": a, "Value_001": b, "Value_002": c})
        return Value(self, node, "Value", False)

    def vector_math(self, operation, a, b=(0.0, 0.0, 0.0), scale=1.0, label=None):
        operands = {"Vector": a, "Vector_001": b}
        if operation == "SCALE":
            operands = {"Vector": a, "Scale": scale}
        node = self._node("ShaderNodeVectorMath", label, {"operation": operation}, operands)
        return Value(self, node, "Value" if operation in ("DOT_PRODUCT", "LENGTH") else "Vector",
                     operation not in ("DOT_PRODUCT", "LENGTH"))

    def binary(self, operation, a, b):
        if not isinstance(a, Value) and not isinstance(b, Value):
            raise ValueError("fold constants in Python before they reach the graph")
        if _is_vector(a) or _is_vector(b):
            if operation == "MULTIPLY" and not _is_vector(b):
                return self.vector_math("SCALE", a, scale=b)
            if operation == "MULTIPLY" and not _is_vector(a):
                return self.vector_math("SCALE", b, scale=a)
            if operation == "DIVIDE" and not _is_vector(b):
                return self.vector_math("SCALE", a, scale=1.0 / b) if not isinstance(b, Value) else \
                    self.vector_math("SCALE", a, scale=self.math("DIVIDE", 1.0, b))
            as_vector = [x if _is_vector(x) else ((x, x, x) if not isinstance(x, Value) else x) for x in (a, b)]
            return self.vector_math(operation, *as_vector)
        return self.math(operation, a, b)

    def noise(self, vector, scale, detail, roughness, label=None):
        """Blender's Noise Texture (3D, distortion 0): Fac, mean 0.5."""
        node = self._node("ShaderNodeTexNoise", label, {"noise_dimensions": "3D"},
                          {"Vector": vector, "Scale": scale, "Detail": detail, "Roughness": roughness},
                          {"Distortion": 0.0})
        return Value(self, node, "Fac", False)

    def map_range(self, value, from_min, from_max, to_min=0.0, to_max=1.0, smooth=False, label=None):
        """Linear (clamped) or smoothstep map of `value` from [from_min, from_max] to [to_min, to_max]."""
        node = self._node("ShaderNodeMapRange", label,
                          {"data_type": "FLOAT", "interpolation_type": "SMOOTHSTEP" if smooth else "LINEAR",
                           "clamp": True},
                          {"Value": value, "From Min": from_min, "From Max": from_max, "To Min": to_min,
                           "To Max": to_max})
        return Value(self, node, "Result", False)

    def separate(self, vector):
        node = self._node("ShaderNodeSeparateXYZ", None, {}, {"Vector": vector})
        return tuple(Value(self, node, axis, False) for axis in "XYZ")

    # --- the definition -----------------------------------------------------------------------------

    def definition(self):
        """The JSON-ready dict; nodes laid out left to right by their depth."""
        rows = {}
        nodes = [dict(self._input_node, location=[-300, 0])]
        for spec in self.nodes:
            depth = self._depth[spec["id"]]
            row = rows.get(depth, 0)
            rows[depth] = row + 1
            nodes.append(dict(spec, location=[200 * depth, -160 * row]))
        last = max(self._depth.values(), default=0)
        nodes.append({"id": "group_output", "type": "NodeGroupOutput", "location": [200 * (last + 1), 0]})
        return {"name": self.name, "tree_type": "ShaderNodeTree", "version": self.version,
                "description": self.description, "inputs": self.inputs, "outputs": self.outputs,
                "nodes": nodes, "links": self.links}


# --- formulas ---------------------------------------------------------------------------------------

def clamp01(x):
    return x.graph.math("ADD", x, 0.0, clamp=True) if isinstance(x, Value) else min(1.0, max(0.0, x))


def minimum(a, b):
    g = a.graph if isinstance(a, Value) else b.graph
    return g.math("MINIMUM", a, b)


def maximum(a, b):
    g = a.graph if isinstance(a, Value) else b.graph
    return g.math("MAXIMUM", a, b)


def mix(a, b, t):
    """a + (b - a) t, for floats or vectors (t a float)."""
    if not isinstance(a, Value) and not isinstance(b, Value):
        difference = tuple(y - x for x, y in zip(a, b)) if isinstance(a, (tuple, list)) else b - a
        return a + difference * t
    return a + (b - a) * t


def smoothstep(edge0, edge1, x):
    return x.graph.map_range(x, edge0, edge1, smooth=True)


def ramp(edge0, edge1, x):
    """Linear 0 -> 1 from edge0 to edge1, clamped."""
    return x.graph.map_range(x, edge0, edge1)
