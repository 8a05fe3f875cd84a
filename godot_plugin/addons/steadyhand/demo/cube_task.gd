extends Node3D
## The seed paper's cube task on the simulated glove (paper section 3.2, docs/cube-task.md of
## the steadyhand repository): a blue cube starts a
## trial; then five red cubes appear one at a time, at equal distance from the start position:
## front, left, right, up, down. A cube is acquired by touching it with the hand and flexing
## the index finger; the hand turns green while the finger is flexed. Per-cube times are
## printed and shown; after `trials` trials the mean time per cube is shown.
##
## The simulated participant is the `sim:` source with motion=reach, which reaches for the same
## five positions and flexes at each. Acquisitions come only from the poses and flex signals the
## tracker delivers, as they would for a person.

const CUBE_NAMES: Array[String] = ["front", "left", "right", "up", "down"]
const CUBE_OFFSETS: Array[Vector3] = [
	Vector3(0, 0, -0.25),
	Vector3(-0.25, 0, 0),
	Vector3(0.25, 0, 0),
	Vector3(0, 0.25, 0),
	Vector3(0, -0.25, 0),
]
const CUBE_EDGE_M := 0.10
const TOUCH_SEGMENT := 7  # SEGMENT_INDEX_PROXIMAL: the knuckle is the touch point
const SEGMENTS: Array[String] = [
	"palm", "index_proximal", "index_intermediate", "index_distal", "index_tip"
]

## Source URIs for the tracker (the simulated participant by default).
@export var sources: String = "sim:?motion=reach&hand=right"
## Number of trials before the summary.
@export var trials: int = 3

var tracker: Node = null
var _home := Vector3.ZERO
var _home_set := false
var _cube: MeshInstance3D
var _hand_parts: Array[MeshInstance3D] = []
var _hand_material := StandardMaterial3D.new()
var _label := Label.new()
var _target := -1  # -1: the blue start cube; 0..4: the red cubes
var _trial := 0
var _t_last := 0.0
var _flexed := false
var _times: Array = []  # per trial, an Array of five times in seconds


func _ready() -> void:
	if not ClassDB.class_exists(&"SteadyhandTracker"):
		push_error("steadyhand: SteadyhandTracker is not available (the native library did not load)")
		return
	tracker = ClassDB.instantiate(&"SteadyhandTracker")
	tracker.name = "SteadyhandTracker"
	tracker.sources = sources
	tracker.flex_began.connect(_on_flex_began)
	tracker.flex_ended.connect(_on_flex_ended)
	add_child(tracker)  # starts the sources (autostart, not in the editor)
	_build_scene()


func _build_scene() -> void:
	var camera := Camera3D.new()
	camera.position = Vector3(0.15, 1.25, 0.45)
	add_child(camera)
	camera.look_at(Vector3(0.15, 1.0, -0.3))
	var light := DirectionalLight3D.new()
	light.rotation_degrees = Vector3(-50, 30, 0)
	add_child(light)
	_hand_material.albedo_color = Color(0.9, 0.75, 0.6)
	for seg in SEGMENTS:
		var part := MeshInstance3D.new()
		var box := BoxMesh.new()
		box.size = Vector3(0.08, 0.02, 0.09) if seg == "palm" else Vector3(0.018, 0.018, 0.03)
		part.mesh = box
		part.material_override = _hand_material
		var constant := "SEGMENT_" + seg.to_upper()
		part.set_meta(&"segment", ClassDB.class_get_integer_constant(&"SteadyhandTracker", constant))
		add_child(part)
		_hand_parts.append(part)
	_cube = MeshInstance3D.new()
	var cube_mesh := BoxMesh.new()
	cube_mesh.size = Vector3.ONE * CUBE_EDGE_M
	_cube.mesh = cube_mesh
	_cube.material_override = StandardMaterial3D.new()
	add_child(_cube)
	_label.position = Vector2(16, 16)
	add_child(_label)
	_show_cube()


func _process(_delta: float) -> void:
	if tracker == null:
		return
	var hand: int = 1
	for part in _hand_parts:
		var segment: int = part.get_meta(&"segment")
		part.visible = (tracker.get_segment_flags(hand, segment) & 1) != 0
		if part.visible:
			part.global_transform = tracker.get_segment_pose(hand, segment)
	var touch: Transform3D = tracker.get_segment_pose(hand, TOUCH_SEGMENT)
	if not _home_set and (tracker.get_segment_flags(hand, TOUCH_SEGMENT) & 2) != 0:
		_home = touch.origin  # the origin: the touch point's first valid position
		_home_set = true
		_show_cube()
	_hand_material.albedo_color = Color(0.2, 0.85, 0.3) if _flexed else Color(0.9, 0.75, 0.6)


func _on_flex_began(_hand: int, _flexion_rad: float) -> void:
	_flexed = true
	if not _home_set or _trial >= trials:
		return
	var touch: Vector3 = tracker.get_segment_pose(1, TOUCH_SEGMENT).origin
	var d := (touch - _cube.position).abs()
	var half := CUBE_EDGE_M / 2.0
	if d.x > half or d.y > half or d.z > half:
		return  # a flex counts only if it begins while the knuckle is inside the cube
	var now := Time.get_ticks_msec() / 1000.0
	if _target < 0:
		_times.append([])
	else:
		_times[_trial].append(now - _t_last)
		var took := now - _t_last
		var cube_name: String = CUBE_NAMES[_target]
		print("steadyhand cube task: trial %d, %s cube in %.2f s" % [_trial + 1, cube_name, took])
	_t_last = now
	_target += 1
	if _target >= CUBE_NAMES.size():
		_target = -1
		_trial += 1
	_show_cube()


func _on_flex_ended(_hand: int, _flexion_rad: float) -> void:
	_flexed = false


func _show_cube() -> void:
	if _cube == null:
		return
	var material := _cube.material_override as StandardMaterial3D
	if _trial >= trials:
		_cube.visible = false
		_label.text = _summary()
		return
	_cube.visible = true
	if _target < 0:
		_cube.position = _home
		material.albedo_color = Color(0.2, 0.4, 1.0)
		_label.text = "Trial %d/%d: touch the blue cube and flex the index finger" % [_trial + 1, trials]
	else:
		_cube.position = _home + CUBE_OFFSETS[_target]
		material.albedo_color = Color(1.0, 0.2, 0.2)
		_label.text = "Trial %d/%d: %s cube" % [_trial + 1, trials, CUBE_NAMES[_target]]


func _summary() -> String:
	var text := "Cube task done (%d trials). Mean time per cube:\n" % trials
	for i in CUBE_NAMES.size():
		var total := 0.0
		for trial in _times:
			total += trial[i]
		text += "  %s: %.2f s\n" % [CUBE_NAMES[i], total / max(1, _times.size())]
	return text
