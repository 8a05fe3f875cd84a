extends Node3D
## The seed paper's cube task on the simulated glove (paper section 3.2, docs/cube-task.md of
## the steadyhand repository): a blue cube starts a trial; then five red cubes appear one at a
## time, at equal distance from the start position: front, left, right, up, down. A cube is
## acquired by touching it with the hand and flexing the index finger; the hand turns green
## while the finger is flexed. After `trials` trials Table 1 is shown.
##
## The task (the cubes, the touch test, flex acquisition, the times, Table 1) runs in the
## library: the tracker node feeds it the hand's pose and every event each frame
## (start_cube_task), and this scene only draws what get_cube_task_state() says.
## The simulated participant is the `sim:` source with motion=cube_task, which holds still at
## the start position for 3 s, then does the task trial after trial.

const SEGMENTS: Array[String] = [
	"palm", "index_proximal", "index_intermediate", "index_distal", "index_tip"
]
const BLUE := Color(0.2, 0.4, 1.0)
const RED := Color(1.0, 0.2, 0.2)
const SKIN := Color(0.9, 0.75, 0.6)
const GREEN := Color(0.2, 0.85, 0.3)
const ROLE_START := 1  # get_cube_task_state().cube_role of the blue start cube
const PHASE_DONE := 3  # get_cube_task_state().phase once every trial is done

## Source URIs for the tracker (the simulated participant by default).
@export var sources: String = "sim:?motion=cube_task&hand=right"
## Number of trials before Table 1.
@export var trials: int = 3
## The results' subject id.
@export var subject_id: String = "S01"

var tracker: Node = null
var _cube: MeshInstance3D
var _cube_mesh := BoxMesh.new()
var _hand_parts: Array[MeshInstance3D] = []
var _hand_material := StandardMaterial3D.new()
var _label := Label.new()
var _acquisitions := 0
var _reported := false


func _ready() -> void:
	if not ClassDB.class_exists(&"SteadyhandTracker"):
		push_error("steadyhand: SteadyhandTracker is not available (the native library did not load)")
		return
	tracker = ClassDB.instantiate(&"SteadyhandTracker")
	tracker.name = "SteadyhandTracker"
	tracker.sources = sources
	var right: int = ClassDB.class_get_integer_constant(&"SteadyhandTracker", &"HAND_RIGHT")
	tracker.start_cube_task(right, trials, subject_id)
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
	_hand_material.albedo_color = SKIN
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
	_cube.mesh = _cube_mesh
	_cube.material_override = StandardMaterial3D.new()
	_cube.visible = false
	add_child(_cube)
	_label.position = Vector2(16, 16)
	add_child(_label)


func _process(_delta: float) -> void:
	if tracker == null:
		return
	var hand: int = 1
	for part in _hand_parts:
		var segment: int = part.get_meta(&"segment")
		part.visible = (tracker.get_segment_flags(hand, segment) & 1) != 0
		if part.visible:
			part.global_transform = tracker.get_segment_pose(hand, segment)
	var state: Dictionary = tracker.get_cube_task_state()
	if state.is_empty():
		return
	_hand_material.albedo_color = GREEN if state.flexed else SKIN
	_cube.visible = state.cube_visible
	_cube.transform = state.cube_transform
	_cube_mesh.size = Vector3.ONE * state.cube_edge_m
	var material := _cube.material_override as StandardMaterial3D
	material.albedo_color = BLUE if state.cube_role == ROLE_START else RED
	_label.text = state.prompt
	if state.acquisitions != _acquisitions:
		_acquisitions = state.acquisitions
		print("steadyhand cube task: ", state.prompt)
	if state.phase == PHASE_DONE:
		_label.text = state.prompt + "\n" + _table()
		if not _reported:
			_reported = true
			print(_label.text)


func _table() -> String:
	var t: Dictionary = tracker.get_cube_task_summary()
	var text := "Table 1 (%d trials), seconds:\n" % t.trials
	for column in ["front", "left", "right", "up", "down", "total"]:
		text += "  %s: mean %.2f  SD %.2f  min %.2f  max %.2f\n" % [
			column, t[column + "_mean_s"], t[column + "_sd_s"], t[column + "_min_s"],
			t[column + "_max_s"]
		]
	return text
