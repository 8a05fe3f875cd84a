extends Node3D
## Follows one hand segment of a SteadyhandTracker: sets this node's global transform to the
## segment's pose every frame. Hides the node while the segment has no valid pose.
##
## The tracker is named by a NodePath and used untyped, so this script compiles even before
## the native class is known to the editor (first open after copying the addon).

## Path to the SteadyhandTracker node.
@export var tracker_path: NodePath
## 0 = left, 1 = right (SteadyhandTracker.HAND_LEFT / HAND_RIGHT).
@export_enum("Left:0", "Right:1") var hand: int = 1
## OpenXR segment name, e.g. "palm", "index_proximal", "index_tip".
@export var segment_name: String = "palm"
## Hide the node while its pose is not valid.
@export var hide_when_invalid: bool = true

var _tracker: Node = null
var _segment: int = -1


func _ready() -> void:
	_tracker = get_node_or_null(tracker_path)
	if _tracker == null or not _tracker.has_method(&"get_segment_pose"):
		push_error("steadyhand: segment follower %s: no SteadyhandTracker at %s" % [name, tracker_path])
		set_process(false)
		return
	var constant := "SEGMENT_" + segment_name.to_upper()
	if not ClassDB.class_has_integer_constant(&"SteadyhandTracker", constant):
		push_error("steadyhand: segment follower %s: unknown segment '%s'" % [name, segment_name])
		set_process(false)
		return
	_segment = ClassDB.class_get_integer_constant(&"SteadyhandTracker", constant)


func _process(_delta: float) -> void:
	var flags: int = _tracker.get_segment_flags(hand, _segment)
	var valid := (flags & 1) != 0  # POSE_ORIENTATION_VALID
	if hide_when_invalid:
		visible = valid
	if valid:
		global_transform = _tracker.get_segment_pose(hand, _segment)
