<?xml version="1.0" encoding="UTF-8" ?>
<class name="SteadyhandTracker" inherits="Node" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">
	<brief_description>
		Drift-free IMU hand tracking: hand segment transforms from steadyhand sources.
	</brief_description>
	<description>
		Owns one native steadyhand tracker. Set [member sources] (one source URI per line, e.g. [code]sim:[/code] for the simulated glove) and add the node to the scene: in a running game it starts when it enters the tree and stops when it leaves ([member autostart]); in the editor it never opens a device. Read [method get_segment_pose] or [method get_hand_pose] every frame. Events are polled once per frame and arrive as signals. Errors of the native library are printed to Godot's error output with the library's message.
	</description>
	<tutorials>
	</tutorials>
	<methods>
		<method name="add_output">
			<return type="int" />
			<param index="0" name="uri" type="String" />
			<description>
				Starts streaming both hands to another program over UDP, from a thread of the library: [code]vmc://HOST[:PORT][/code] for VMC receivers (the 16 humanoid bones of each hand in Unity's frame, the wrists as trackers), [code]osc://HOST:PORT[/code] for steadyhand's own OSC address space (one message per segment). Keys such as [code]rate_hz[/code] (default 60): docs/uris.md; what is sent: docs/vmc.md. Returns the output's id, or -1 after printing an error.
			</description>
		</method>
		<method name="add_source">
			<return type="int" />
			<param index="0" name="uri" type="String" />
			<description>
				Opens a source from a URI (see the addon README; e.g. [code]"sim:"[/code], [code]"yost:/dev/ttyACM0?segment=palm"[/code], [code]"natnet://127.0.0.1"[/code]). Returns its id, or -1 after printing the library's error message. The device is opened when the tracker starts (at once if it is running).
			</description>
		</method>
		<method name="calibrate">
			<return type="bool" />
			<param index="0" name="hand" type="int" />
			<description>
				Flat-hand tare of [param hand]: hold the hand flat, palm down, pointing forward, then call. Sets the mounting offsets and the heading alignment. The tracker must be running. Emits [signal calibration_done].
			</description>
		</method>
		<method name="enumerate_serial_ports" qualifiers="const">
			<return type="Array" />
			<description>
				The serial ports of this machine now, one [Dictionary] each: [code]path[/code] (the PATH of a [code]yost:PATH?segment=..[/code] source), [code]description[/code], [code]serial_number[/code], [code]usb_vid[/code], [code]usb_pid[/code] (0 unless [code]is_usb[/code]), [code]is_usb[/code], [code]is_yost[/code] (Yost Labs' vendor id: a 3-Space sensor) and [code]is_yost_v3[/code] (a 3-Space 3.0 device, which the library cannot drive). Pseudo-terminals are never listed. Empty after printing the library's error if the ports cannot be listed (Linux without libserialport).
			</description>
		</method>
		<method name="get_cube_task_state" qualifiers="const">
			<return type="Dictionary" />
			<description>
				The cube task's state, to render: [code]phase[/code] (0 waiting for the hand, 1 blue cube, 2 red cube, 3 done), [code]red_cube[/code] (0-4, else -1) and [code]cube_name[/code], [code]trial[/code], [code]trials[/code], [code]trials_done[/code], [code]acquisitions[/code], [code]flex_events[/code], [code]touching[/code], [code]flexed[/code] (draw the hand green), [code]cube_visible[/code], [code]cube_role[/code] (1 the blue start cube, 2 a red cube), [code]cube_transform[/code] (the shown cube's centre as a Transform3D with an identity basis), [code]cube_edge_m[/code], [code]origin_transform[/code], [code]last_time_s[/code], [code]last_acquired_ns[/code] and [code]prompt[/code] (what to tell the participant). Empty after printing an error if no task was started.
			</description>
		</method>
		<method name="get_cube_task_summary" qualifiers="const">
			<return type="Dictionary" />
			<description>
				The paper's Table 1 over the completed trials: [code]trials[/code], and for each column ([code]front[/code], [code]left[/code], [code]right[/code], [code]up[/code], [code]down[/code], [code]total[/code]) [code]COLUMN_n[/code], [code]COLUMN_mean_s[/code], [code]COLUMN_sd_s[/code] (the sample SD), [code]COLUMN_min_s[/code], [code]COLUMN_max_s[/code].
			</description>
		</method>
		<method name="get_cube_task_trial" qualifiers="const">
			<return type="Dictionary" />
			<param index="0" name="index" type="int" />
			<description>
				Completed trial [param index] (from 0): [code]trial[/code] (from 1), [code]front_s[/code], [code]left_s[/code], [code]right_s[/code], [code]up_s[/code], [code]down_s[/code], [code]total_s[/code], [code]started_ns[/code], [code]finished_ns[/code]. Empty after printing an error if there is no such trial.
			</description>
		</method>
		<method name="get_hand_pose" qualifiers="const">
			<return type="Dictionary" />
			<param index="0" name="hand" type="int" />
			<description>
				All 26 segments of [param hand] from one consistent snapshot: a Dictionary from segment ([constant SEGMENT_PALM] ... [constant SEGMENT_LITTLE_TIP]) to [Transform3D]. Read it once per frame rather than calling [method get_segment_pose] 26 times.
			</description>
		</method>
		<method name="get_hand_state" qualifiers="const">
			<return type="Dictionary" />
			<param index="0" name="hand" type="int" />
			<description>
				Keys [code]active[/code] (a channel is bound to the hand), [code]index_flexed[/code], [code]index_flexion_rad[/code] and [code]timestamp_ns[/code].
			</description>
		</method>
		<method name="get_hand_pose_in_mode" qualifiers="const">
			<return type="Dictionary" />
			<param index="0" name="hand" type="int" />
			<param index="1" name="mode" type="int" enum="SteadyhandTracker.FilterMode" />
			<description>
				The hand as correction mode [param mode] sees it, from the same samples as the tracker's own mode, in the form [method get_hand_pose] gives (segment index -&gt; [Transform3D]). The tracker's own mode gives [method get_hand_pose]'s hand; [constant FILTER_MODE_OFF] always works; the other corrected mode needs [member compare_modes] (else an error is printed and identity transforms are returned). Not wait-free: it solves the hand (a few microseconds).
			</description>
		</method>
		<method name="get_hand_truth" qualifiers="const">
			<return type="Dictionary" />
			<param index="0" name="hand" type="int" />
			<description>
				The hand's ground truth where the sources know it (the simulator), in the form [method get_hand_pose] gives (segment index -&gt; [Transform3D]), all segments from one solve. Empty when no truth is known (live sources): that is not an error. Not wait-free: it solves the hand (a few microseconds).
			</description>
		</method>
		<method name="get_output_status" qualifiers="const">
			<return type="Dictionary" />
			<param index="0" name="output_id" type="int" />
			<description>
				An output's counters: [code]id[/code], [code]uri[/code], [code]rate_hz[/code], [code]ticks[/code], [code]missed_ticks[/code], [code]messages[/code], [code]datagrams[/code], [code]bytes[/code], [code]send_errors[/code], [code]started_ns[/code], [code]last_send_ns[/code], [code]last_result[/code], [code]last_error[/code]. Empty after printing an error if there is no such output.
			</description>
		</method>
		<method name="get_segment_flags" qualifiers="const">
			<return type="int" />
			<param index="0" name="hand" type="int" />
			<param index="1" name="segment" type="int" />
			<description>
				The [enum PoseFlags] of the segment's pose: 0 while there is no data.
			</description>
		</method>
		<method name="get_segment_pose" qualifiers="const">
			<return type="Transform3D" />
			<param index="0" name="hand" type="int" />
			<param index="1" name="segment" type="int" />
			<description>
				The pose of one hand segment in metres, right-handed Y up (Godot's convention, applied by the native library): the basis is the joint's orientation (-Z along the bone toward the fingertip, +Y out of the back of the hand), the origin its position. Identity while there is no data; check [method get_segment_flags].
			</description>
		</method>
		<method name="get_source_count" qualifiers="const">
			<return type="int" />
			<description>
				Number of open sources.
			</description>
		</method>
		<method name="get_source_id" qualifiers="const">
			<return type="int" />
			<param index="0" name="index" type="int" />
			<description>
				The id of the [param index]-th open source, or -1.
			</description>
		</method>
		<method name="get_channel_count" qualifiers="const">
			<return type="int" />
			<description>
				How many channels (IMUs, markers, rigid bodies) the tracker's sources declared; 0 before any source is added.
			</description>
		</method>
		<method name="get_channel_statistics" qualifiers="const">
			<return type="Dictionary" />
			<param index="0" name="index" type="int" />
			<description>
				How old the channel's data is, and why (channel [param index], from 0 to [method get_channel_count] - 1): [code]id[/code], [code]name[/code], [code]hand[/code], [code]segment[/code] (its binding), [code]samples[/code], [code]sequence_gaps[/code], [code]last_sample_ns[/code], [code]last_published_ns[/code], and for each stage of a sample's way to a readable pose — [code]transport_wait[/code], [code]decode[/code], [code]filter[/code], [code]solve[/code], [code]publish[/code] and [code]total[/code] — the keys [code]STAGE_count[/code], [code]STAGE_last_ns[/code], [code]STAGE_p50_ns[/code], [code]STAGE_p99_ns[/code] and [code]STAGE_max_ns[/code]. For displays, not per frame. Empty after printing an error if there is no such channel.
			</description>
		</method>
		<method name="get_source_status" qualifiers="const">
			<return type="Dictionary" />
			<param index="0" name="source_id" type="int" />
			<description>
				The source's health: [code]id[/code], [code]uri[/code], [code]state[/code] ([enum SourceState]), [code]state_name[/code], [code]connected[/code], [code]channel_count[/code], [code]sample_rate_hz[/code], [code]packets[/code], [code]errors[/code], [code]checksum_errors[/code], [code]resyncs[/code], [code]dropped_bytes[/code], [code]dropped_frames[/code], [code]malformed_packets[/code], [code]reconnects[/code], [code]last_sample_ns[/code], [code]device[/code], [code]firmware[/code], [code]last_error[/code]. Empty after printing an error if there is no such source.
			</description>
		</method>
		<method name="get_version" qualifiers="const">
			<return type="String" />
			<description>
				The native library's version, e.g. [code]"0.2.0"[/code].
			</description>
		</method>
		<method name="is_running" qualifiers="const">
			<return type="bool" />
			<description>
				Whether the sources' threads are running.
			</description>
		</method>
		<method name="poll_events">
			<return type="int" />
			<description>
				Takes every pending event from the library and emits the signals. Called automatically each frame while the node is in the tree and running; call it yourself for a tracker that is not in the tree. Returns the number of events.
			</description>
		</method>
		<method name="remove_output">
			<return type="bool" />
			<param index="0" name="output_id" type="int" />
			<description>
				Stops an output. Returns [code]false[/code] after printing an error if there is no such output.
			</description>
		</method>
		<method name="remove_source">
			<return type="bool" />
			<param index="0" name="source_id" type="int" />
			<description>
				Stops and removes a source.
			</description>
		</method>
		<method name="reset_calibration">
			<return type="bool" />
			<param index="0" name="hand" type="int" />
			<description>
				Clears the hand's mounting offsets and the heading alignment.
			</description>
		</method>
		<method name="start">
			<return type="bool" />
			<description>
				Opens the sources (those of [member sources] and those added with [method add_source]) and starts their threads. Returns false after printing the library's error message.
			</description>
		</method>
		<method name="start_cube_task">
			<return type="bool" />
			<param index="0" name="hand" type="int" />
			<param index="1" name="trials" type="int" />
			<param index="2" name="subject_id" type="String" />
			<description>
				Starts the paper's cube task (docs/cube-task.md) in the library, replacing any earlier one: from now on [method poll_events] feeds it the hand's pose and every event each frame, and [method get_cube_task_state] says what to draw. The rules (the cubes, the touch test, flex acquisition, the times, Table 1) are the library's; positions are in this node's space. Returns [code]false[/code] after printing an error for a bad hand or trial count (1 to 1000).
			</description>
		</method>
		<method name="stop">
			<return type="bool" />
			<description>
				Stops every source and joins its thread; poses keep their last values.
			</description>
		</method>
		<method name="stop_cube_task">
			<return type="void" />
			<description>
				Ends the cube task (its results are gone).
			</description>
		</method>
		<method name="write_cube_task_csv">
			<return type="bool" />
			<param index="0" name="results_path" type="String" />
			<param index="1" name="table1_path" type="String" />
			<description>
				Writes the completed trials as the results CSV and Table 1 as CSV (docs/cube-task.md); an empty path is skipped. Returns [code]false[/code] after printing an error.
			</description>
		</method>
	</methods>
	<members>
		<member name="autostart" type="bool" setter="set_autostart" getter="get_autostart" default="true">
			Start when the node enters the tree in a running game (never in the editor), and stop when it leaves.
		</member>
		<member name="compare_modes" type="bool" setter="set_compare_modes" getter="get_compare_modes" default="false">
			Runs every correction mode alongside the tracker's own on the same samples, so that [method get_hand_pose_in_mode] can show the hand in any of them at once (two more filter updates per IMU sample). Takes effect when the native tracker is created: set it before the first [method add_source], [method start] or read (in the inspector, or before adding the node); later changes are refused with an error.
		</member>
		<member name="publish_xr_hand_trackers" type="bool" setter="set_publish_xr_hand_trackers" getter="get_publish_xr_hand_trackers" default="false">
			Godot 4.3+: in a running game (never in the editor), register one [XRHandTracker] per hand with [XRServer], named [member xr_left_hand_tracker_name] and [member xr_right_hand_tracker_name], and write both hands to them every frame (each hand from one snapshot): the 26 joint transforms and flags, [member XRHandTracker.has_tracking_data], and the palm as the tracker's [code]"default"[/code] pose. An [XRHandModifier3D] whose [member XRHandModifier3D.hand_tracker] is that name, under an [XRNode3D] whose [member XRNode3D.tracker] is that name, then shows the hand. Joint bases use the axes of Godot's hand trackers (+Y along the bone toward the fingertip, -Z out of the back of the hand), not those of [method get_segment_pose]. The trackers are removed when the node leaves the tree. If [XRServer] already has a tracker of that name (an OpenXR runtime's, another node's), it is not replaced: an error is printed once and that hand is not published until its name changes. On Godot 4.2 an error says once that XR hand trackers are unavailable, and nothing else changes.
		</member>
		<member name="sources" type="String" setter="set_sources" getter="get_sources" default="&quot;&quot;">
			Source URIs, separated by whitespace (one per line in the inspector). URIs percent-encode spaces. Applied at the next [method start].
		</member>
		<member name="xr_left_hand_tracker_name" type="String" setter="set_xr_left_hand_tracker_name" getter="get_xr_left_hand_tracker_name" default="&quot;/user/steadyhand/left&quot;">
			The [XRServer] name of the left hand's [XRHandTracker] (see [member publish_xr_hand_trackers]). The default does not collide with an OpenXR runtime's [code]/user/hand_tracker/left[/code]. A change takes effect at the next frame. Empty: the left hand is not published.
		</member>
		<member name="xr_right_hand_tracker_name" type="String" setter="set_xr_right_hand_tracker_name" getter="get_xr_right_hand_tracker_name" default="&quot;/user/steadyhand/right&quot;">
			The [XRServer] name of the right hand's [XRHandTracker] (see [member publish_xr_hand_trackers]). The default does not collide with an OpenXR runtime's [code]/user/hand_tracker/right[/code]. A change takes effect at the next frame. Empty: the right hand is not published.
		</member>
	</members>
	<signals>
		<signal name="calibration_done">
			<param index="0" name="hand" type="int" />
			<description>
				A calibration of [param hand] finished.
			</description>
		</signal>
		<signal name="flex_began">
			<param index="0" name="hand" type="int" />
			<param index="1" name="flexion_rad" type="float" />
			<description>
				The index finger of [param hand] flexed past the begin threshold (default 1.0 rad of MCP + PIP flexion).
			</description>
		</signal>
		<signal name="flex_ended">
			<param index="0" name="hand" type="int" />
			<param index="1" name="flexion_rad" type="float" />
			<description>
				The index finger came back below the end threshold (default 0.7 rad).
			</description>
		</signal>
		<signal name="source_connected">
			<param index="0" name="source_id" type="int" />
			<description>
				A source started delivering samples.
			</description>
		</signal>
		<signal name="source_disconnected">
			<param index="0" name="source_id" type="int" />
			<description>
				A source was lost (unplugged, server gone); it retries on its own.
			</description>
		</signal>
		<signal name="source_finished">
			<param index="0" name="source_id" type="int" />
			<description>
				A finite source (replay, simulation with a duration) reached its end.
			</description>
		</signal>
	</signals>
	<constants>
		<constant name="FILTER_MODE_OFF" value="0" enum="FilterMode">
			The gyroscope alone, uncorrected (for [method get_hand_pose_in_mode]).
		</constant>
		<constant name="FILTER_MODE_PAPER" value="1" enum="FilterMode">
			The paper's correction.
		</constant>
		<constant name="FILTER_MODE_IMPROVED" value="2" enum="FilterMode">
			The improved correction.
		</constant>
		<constant name="HAND_LEFT" value="0" enum="Hand">
			The left hand.
		</constant>
		<constant name="HAND_RIGHT" value="1" enum="Hand">
			The right hand.
		</constant>
		<constant name="SEGMENT_PALM" value="0" enum="Segment">
			OpenXR hand joint [code]palm[/code].
		</constant>
		<constant name="SEGMENT_WRIST" value="1" enum="Segment">
			OpenXR hand joint [code]wrist[/code].
		</constant>
		<constant name="SEGMENT_THUMB_METACARPAL" value="2" enum="Segment">
			OpenXR hand joint [code]thumb_metacarpal[/code].
		</constant>
		<constant name="SEGMENT_THUMB_PROXIMAL" value="3" enum="Segment">
			OpenXR hand joint [code]thumb_proximal[/code].
		</constant>
		<constant name="SEGMENT_THUMB_DISTAL" value="4" enum="Segment">
			OpenXR hand joint [code]thumb_distal[/code].
		</constant>
		<constant name="SEGMENT_THUMB_TIP" value="5" enum="Segment">
			OpenXR hand joint [code]thumb_tip[/code].
		</constant>
		<constant name="SEGMENT_INDEX_METACARPAL" value="6" enum="Segment">
			OpenXR hand joint [code]index_metacarpal[/code].
		</constant>
		<constant name="SEGMENT_INDEX_PROXIMAL" value="7" enum="Segment">
			OpenXR hand joint [code]index_proximal[/code].
		</constant>
		<constant name="SEGMENT_INDEX_INTERMEDIATE" value="8" enum="Segment">
			OpenXR hand joint [code]index_intermediate[/code].
		</constant>
		<constant name="SEGMENT_INDEX_DISTAL" value="9" enum="Segment">
			OpenXR hand joint [code]index_distal[/code].
		</constant>
		<constant name="SEGMENT_INDEX_TIP" value="10" enum="Segment">
			OpenXR hand joint [code]index_tip[/code].
		</constant>
		<constant name="SEGMENT_MIDDLE_METACARPAL" value="11" enum="Segment">
			OpenXR hand joint [code]middle_metacarpal[/code].
		</constant>
		<constant name="SEGMENT_MIDDLE_PROXIMAL" value="12" enum="Segment">
			OpenXR hand joint [code]middle_proximal[/code].
		</constant>
		<constant name="SEGMENT_MIDDLE_INTERMEDIATE" value="13" enum="Segment">
			OpenXR hand joint [code]middle_intermediate[/code].
		</constant>
		<constant name="SEGMENT_MIDDLE_DISTAL" value="14" enum="Segment">
			OpenXR hand joint [code]middle_distal[/code].
		</constant>
		<constant name="SEGMENT_MIDDLE_TIP" value="15" enum="Segment">
			OpenXR hand joint [code]middle_tip[/code].
		</constant>
		<constant name="SEGMENT_RING_METACARPAL" value="16" enum="Segment">
			OpenXR hand joint [code]ring_metacarpal[/code].
		</constant>
		<constant name="SEGMENT_RING_PROXIMAL" value="17" enum="Segment">
			OpenXR hand joint [code]ring_proximal[/code].
		</constant>
		<constant name="SEGMENT_RING_INTERMEDIATE" value="18" enum="Segment">
			OpenXR hand joint [code]ring_intermediate[/code].
		</constant>
		<constant name="SEGMENT_RING_DISTAL" value="19" enum="Segment">
			OpenXR hand joint [code]ring_distal[/code].
		</constant>
		<constant name="SEGMENT_RING_TIP" value="20" enum="Segment">
			OpenXR hand joint [code]ring_tip[/code].
		</constant>
		<constant name="SEGMENT_LITTLE_METACARPAL" value="21" enum="Segment">
			OpenXR hand joint [code]little_metacarpal[/code].
		</constant>
		<constant name="SEGMENT_LITTLE_PROXIMAL" value="22" enum="Segment">
			OpenXR hand joint [code]little_proximal[/code].
		</constant>
		<constant name="SEGMENT_LITTLE_INTERMEDIATE" value="23" enum="Segment">
			OpenXR hand joint [code]little_intermediate[/code].
		</constant>
		<constant name="SEGMENT_LITTLE_DISTAL" value="24" enum="Segment">
			OpenXR hand joint [code]little_distal[/code].
		</constant>
		<constant name="SEGMENT_LITTLE_TIP" value="25" enum="Segment">
			OpenXR hand joint [code]little_tip[/code].
		</constant>
		<constant name="SEGMENT_COUNT" value="26">
			Number of segments.
		</constant>
		<constant name="SOURCE_STOPPED" value="0" enum="SourceState">
			Source state [code]stopped[/code].
		</constant>
		<constant name="SOURCE_CONNECTING" value="1" enum="SourceState">
			Source state [code]connecting[/code].
		</constant>
		<constant name="SOURCE_CONNECTED" value="2" enum="SourceState">
			Source state [code]connected[/code].
		</constant>
		<constant name="SOURCE_DISCONNECTED" value="3" enum="SourceState">
			Source state [code]disconnected[/code].
		</constant>
		<constant name="SOURCE_FAILED" value="4" enum="SourceState">
			Source state [code]failed[/code].
		</constant>
		<constant name="SOURCE_FINISHED" value="5" enum="SourceState">
			Source state [code]finished[/code].
		</constant>
		<constant name="POSE_ORIENTATION_VALID" value="1" enum="PoseFlags" is_bitfield="true">
			The orientation is valid.
		</constant>
		<constant name="POSE_POSITION_VALID" value="2" enum="PoseFlags" is_bitfield="true">
			The position is valid.
		</constant>
		<constant name="POSE_ORIENTATION_TRACKED" value="4" enum="PoseFlags" is_bitfield="true">
			The orientation comes from a sensor on this segment.
		</constant>
		<constant name="POSE_POSITION_TRACKED" value="8" enum="PoseFlags" is_bitfield="true">
			The position comes from a live position channel.
		</constant>
		<constant name="POSE_INFERRED" value="16" enum="PoseFlags" is_bitfield="true">
			The pose is inferred (coupling rule or rest pose).
		</constant>
		<constant name="POSE_STALE" value="32" enum="PoseFlags" is_bitfield="true">
			An input of this pose is stale; the last value is held.
		</constant>
	</constants>
</class>
