@tool
extends EditorPlugin
## Editor plugin of the steadyhand addon. The GDExtension loads without it; enabling the
## plugin only checks, once, that the native library is present and says so in the output.


func _enter_tree() -> void:
	if not ClassDB.class_exists(&"SteadyhandTracker"):
		push_warning(
			(
				"steadyhand: the native library did not load (see the errors above);"
				+ " build and install it with `cmake --install <build> --component godot"
				+ " --prefix <project>`, then restart the editor"
			)
		)


func _exit_tree() -> void:
	pass
