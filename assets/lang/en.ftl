# printready's words in English (Project Fluent). Every message has the same variables in each
# language; a count chooses its plural with a selector ([one], *[other]), so each sentence is right
# for every number.

step_import = Import
step_connectedness = One piece
step_balance = Stands up
step_strength = Strong
step_export = Export

size =
    { $triangles ->
        [one] 1 triangle
       *[other] { $triangles } triangles
    }, { $x_mm } x { $y_mm } x { $z_mm } mm (grid squares are 10 mm)
cannot_read = { $file } cannot be read: { $why }
loading_reading = Opening { $file }: reading, { $percent }%
loading_building = Opening { $file }: welding and cleaning it…
import_done = Your model is in. Next we check that it prints in one piece.
import_none = Open a model to begin.
working_on = Checking: { $steps }…
checking = checking…
next = Next: { $step } ▶

# What the analyses found. Beside the model drawn in their colours (the app, the class report):
one_piece = It prints as one piece, standing on the build plate.
nothing_to_print = There is nothing to print: every part is too thin for the printer.
pieces =
    { $pieces ->
        [one] It prints as one piece.
       *[other] It prints as { $pieces } pieces: the red ones, numbered, come loose from the green one.
    }
pieces_floating =
    { $floating ->
        [one] One of them floats in the air.
       *[other] { $floating } of them float in the air.
    }
weak_joint = It is one piece, but it hangs together only at a thin point or edge.
stands =
    { $degrees ->
        [one] It stands: you must tilt it { $degrees } degree before it falls over.
       *[other] It stands: you must tilt it { $degrees } degrees before it falls over.
    }
falls = It falls over: its weight is { $past_mm } mm past the edge it stands on.
wobbly =
    { $degrees ->
        [one] It falls at a touch: a tilt of { $degrees } degree tips it over.
       *[other] It falls at a touch: a tilt of { $degrees } degrees tips it over.
    }
strong = It is strong: it survives a drop from the table, { $factor } times over.
strong_nothing_hangs = It is strong: no part of it hangs on another.
too_thin =
    { $places ->
        [one] One place is too thin to print: { $thinnest_mm } mm (the orange dot).
       *[other] { $places } places are too thin to print, the thinnest { $thinnest_mm } mm (orange dots).
    }
breaks = It would break in a drop where it is red: it holds only { $percent }% of the force.
buckles = It is too slender: in a drop it would bend sideways and snap, it holds only { $percent }% of the force.

# ... and in plain text (the terminal), where places are said in millimetres:
point = ({ $x_mm }, { $y_mm }, { $z_mm }) mm
pieces_apart =
    { $loose ->
        [one] It prints as { $pieces } pieces: one comes loose from the main one, at { $place }.
       *[other] It prints as { $pieces } pieces: { $loose } come loose from the main one, the first at { $place }.
    }
pieces_meet = They meet only at { $joint }, at { $place }.
weak_joint_at = It is one piece, but it hangs together only at { $joint }, at { $place }.
joint_edge = an edge
joint_point = a point
joint_neck = a thin neck
tips_over = It tips over the edge from { $from } to { $to }.
tilt_wanted =
    { $degrees ->
        [one] A tilt of at least { $degrees } degree is wanted.
       *[other] A tilt of at least { $degrees } degrees is wanted.
    }
too_thin_near =
    { $places ->
        [one] One place is too thin to print: { $thinnest_mm } mm, near { $place }.
       *[other] { $places } places are too thin to print, the thinnest { $thinnest_mm } mm, near { $place }.
    }
breaks_at = It would break in a drop at { $axis } = { $offset_mm } mm, near { $place }: it holds only { $percent }% of the force.
breaks_near = It would break in a drop near { $place }: it holds only { $percent }% of the force.
buckles_near = It is too slender near { $place }: in a drop it would bend sideways and snap, it holds only { $percent }% of the force. Make it thicker or shorter.
held_unjudged = Where it is held up from both sides, like a bridge's deck, it is not checked yet: that needs the full strength test.
held_too_thin = Where it is held up from both sides, like a bridge's deck, it is in places too thin for the strength test to check.

seems_pieces =
    { $pieces ->
        [one] As built it is one piece; checking how it prints…
       *[other] As built it is { $pieces } pieces; checking how it prints…
    }
seems_to_stand = It looks as if it stands; checking with its real weight…
seems_to_fall = It looks as if it falls over; checking with its real weight…
checking_strength = Checking it more closely…

fix_it = Fix it
looking_for_fixes = looking for fixes…
fix_strut = Join piece { $number } to the rest with a { $length_mm } mm strut: { $piece }
fix_pedestal = Put it on a { $height_mm } mm pedestal
fix_flatten = Flatten the bottom { $percent }% into a foot
fix_reinforce = Add a strut { $thickness_mm } mm thick through the weak place
fix_stiffen = Add a strut { $thickness_mm } mm thick up the slender part
fix_thicken = Make the thin wall { $by_mm } mm thicker

piece_floating = it floats { $place } and is { $size_mm } mm across
piece_standing = it stands apart { $place } and is { $size_mm } mm across
place = { $height } { $side }
place_high = high up
place_halfway = halfway up
place_low = low down
side_left = on the left
side_right = on the right
side_front = at the front
side_back = at the back
side_middle = in the middle

why_join_floating = Piece { $number } floats in the air: the printer cannot print it there, with nothing under it.
why_join_apart = Piece { $number } stands apart: it comes off the build plate as a piece of its own.
why_pedestal = It would fall over: a { $height_mm } mm pedestal under the whole model makes it stand.
why_flatten = It would fall over: flattening the bottom { $percent }% of its height gives it a foot to stand on.
why_hold = It would break in a drop where it is thinnest across: a strut { $thickness_mm } mm thick and { $length_mm } mm long through it makes it hold.
why_hold_more = It would break in a drop where it is thinnest across: a strut { $thickness_mm } mm thick and { $length_mm } mm long through it makes it stronger, though not yet strong enough.
why_stiffen = It is too slender and would bend sideways and snap in a drop: a strut { $thickness_mm } mm thick and { $length_mm } mm long up it makes it hold.
why_stiffen_more = It is too slender and would bend sideways and snap in a drop: a strut { $thickness_mm } mm thick and { $length_mm } mm long up it makes it stiffer, though not yet stiff enough.
why_thicken = A wall is { $wall_mm } mm thin, too thin to print: making it { $by_mm } mm thicker makes it print.
why_thicken_more = A wall is { $wall_mm } mm thin, too thin to print: making it { $by_mm } mm thicker helps, though some of it stays too thin.

give_it_a_foot = Give it a foot
pedestal = pedestal
flatten_bottom = flatten the bottom
do_it = Do it

test_balance = Test it: let it go
sim_watch = Watch…
sim_fell =
    { $degrees ->
        [one] It fell over and lies tilted { $degrees } degree.
       *[other] It fell over and lies tilted { $degrees } degrees.
    }
sim_stands = It stands.
sim_nudged =
    { $degrees ->
        [one] It leaned { $degrees } degree, close to falling, and stood back up.
       *[other] It leaned { $degrees } degrees, close to falling, and stood back up.
    }
sim_again = Again
sim_nudge = Give it a nudge
sim_close = Put it back

look_inside = Look inside: cut the model
cut_flat = flat
cut_side = side to side
cut_front = front to back
cut_where = where
cut_holds = The cut is { $area_mm2 } mm² of plastic; near here it holds { $factor } times what a drop puts on it.
cut_weak = The cut is { $area_mm2 } mm² of plastic; near here it holds only { $percent }% of what a drop puts on it.
cut_free = The cut is { $area_mm2 } mm² of plastic; nothing hangs on a cut this way.

tool = Tool:
tool_strut = Strut
tool_thicken = Thicken
tool_delete = Delete piece
hint_strut = press on the model, drag to where the strut should end, let go
hint_thicken = hold the button on a thin place: the longer, the thicker
hint_delete = click a piece to take it away
undo = ⟲ Undo
redo = ⟳ Redo
refused = That did not work: { $why }

too_many_triangles = it has { $triangles } triangles, more than the { $limit } the app works with at once; make it simpler in Blocks, or check it with `printready check`, which has no limit
at_line = line { $line }: { $problem }
problem_cannot_open = cannot open the file: { $why }
problem_cannot_read = cannot read the file: { $why }
problem_folder = this is a folder, not a model file
problem_too_large = the file is { $size_gb } GB; printready opens models up to { $limit_gb } GB
problem_unknown_type = printready reads .obj, .stl, .ply, .3mf, .gltf and .glb files, and this is none of them
problem_empty = the file is empty
problem_no_triangles = the file has no triangles
problem_zero_area = every triangle of the file has zero area
problem_not_text = binary data: this is not a text { $format } file
problem_unreadable = this is not a readable { $format } file
problem_too_short =
    { $bytes ->
        [one] too short to be an STL file (1 byte)
       *[other] too short to be an STL file ({ $bytes } bytes)
    }
problem_truncated =
    { $triangles ->
        [one] not an STL file, or one cut short: it says it has 1 triangle, but it is too short for it
       *[other] not an STL file, or one cut short: it says it has { $triangles } triangles, but it is too short for them
    }
problem_number_count =
    { $needed ->
        [one] a { $element } needs 1 number, this one has { $found }
       *[other] a { $element } needs { $needed } numbers, this one has { $found }
    }
problem_not_a_number = '{ $text }' in a { $element } is not a number
problem_not_finite = a { $element } has the coordinate '{ $text }', which is not a finite number
problem_few_corners = a { $element } needs at least 3 corners, this one has { $found }
problem_not_an_index = face corner '{ $text }' is not a vertex number
problem_bad_reference = a { $element } refers to { $target } { $index }, but the file has { $count }
problem_missing = { $element } { $number } has no '{ $field }'
problem_missing_object = the file places object { $id }, which is not in it
problem_too_deep =
    { $levels ->
        [one] its parts nest more than 1 level deep
       *[other] its parts nest more than { $levels } levels deep
    }
problem_too_many =
    { $objects ->
        [one] its parts place more than 1 object
       *[other] its parts place more than { $objects } objects
    }
problem_buffer_missing = the glTF file's data { $buffer } is in { $file }, which cannot be read: { $why }
problem_buffer_not_looked_for = the glTF file's data { $buffer } is in { $file }, which was not looked for
problem_buffer_not_in_glb = the GLB file has no data block, but it says its data is there
problem_buffer_unreadable = the glTF file's data { $buffer } is not written as data can be
problem_buffer_too_short =
    { $needed ->
        [one] the glTF file's data { $buffer } should have 1 byte, but has { $found }
       *[other] the glTF file's data { $buffer } should have { $needed } bytes, but has { $found }
    }
problem_accessor_out_of_range =
    { $length ->
        [one] the glTF file's list { $accessor } reads up to byte { $end } of data that has 1 byte
       *[other] the glTF file's list { $accessor } reads up to byte { $end } of data that has { $length } bytes
    }
problem_accessor_positions = the glTF file's list { $accessor } should hold corner positions as three decimal numbers each
problem_accessor_indices = the glTF file's list { $accessor } should hold corner numbers as whole numbers
problem_accessor_sparse = the glTF file's list { $accessor } is a sparse list, which printready does not read
element_vertex = vertex
element_texture_coordinate = texture coordinate
element_normal = normal
element_colour = colour
element_face = face
element_facet = facet
element_triangle = triangle
element_object = object
trouble_not_found = there is no such file or folder
trouble_no_permission = printready is not allowed to
trouble_disk_full = the disk is full
trouble_other = the computer did not allow it
warning_comma_decimals = numbers use a comma as decimal separator; read as points
warning_materials_not_looked_for = materials file { $file } not looked for: colours left grey
warning_materials_unread = materials file { $file } not read ({ $why }): colours left grey
warning_materials_not_a_file = materials file { $file } is not a file: colours left grey
warning_materials_too_large = materials file { $file } is { $bytes } bytes, more than a materials file ever has: colours left grey
warning_materials_broken = materials file { $file } is broken ({ $why }): colours left grey
warning_materials_unreadable = materials file { $file } does not read as one: colours left grey
refused_nothing_there = there is no part of the model there
refused_last_piece = the last piece cannot be taken away
refused_too_small = it is too small to make
refused_flatten = flatten more than nothing and less than all of it
refused_strut_ends = a strut needs two different ends: drag from one place to another
export_cannot_write = cannot write { $file }: { $why }
export_empty = the model has nothing solid to print
export_union_failed = its pieces could not be made into one solid
export_failed = something went wrong while saving

ready = Every check is happy: your model is ready to print.
save = Save { $name } for the printer
saving = saving…
saved = Saved { $name } in { $folder }
not_saved = Not saved: { $why }
# What saving for the printer mended, in the panel and on the terminal.
repaired_holes =
    { $holes ->
        [one] closed 1 hole in the surface
       *[other] closed { $holes } holes in the surface
    }
repaired_gaps =
    { $pairs ->
        [one] joined 1 pair of pieces a hairline apart
       *[other] joined { $pairs } pairs of pieces a hairline apart
    }
repaired_specks =
    { $specks ->
        [one] left out 1 speck too small to print
       *[other] left out { $specks } specks too small to print
    }
repaired_hollows =
    { $hollows ->
        [one] filled 1 hollow sealed inside
       *[other] filled { $hollows } hollows sealed inside
    }
teacher = For the teacher
teacher_warning = The checks reject this model: the print may come out in pieces, fall over or break.
export_anyway = Export anyway

models = Models
no_models = No models found: open one with printready MODEL, or name the class's folder with --models DIR.
models_search = Search by name
models_none_match = No model has that in its name.
models_autosaves = Blocks auto-saves
models_not_checked = not checked yet: open it to check it
just_now = just now
minutes_ago = { $minutes } min ago
hours_ago =
    { $hours ->
        [one] 1 hour ago
       *[other] { $hours } hours ago
    }
days_ago =
    { $days ->
        [one] 1 day ago
       *[other] { $days } days ago
    }

language_code = en
report_title = Class report: ready to print?
report_summary =
    { $models ->
        [one] 1 model
       *[other] { $models } models
    } from { $folders }, printed { $size_mm } mm long: { $attention ->
        [one] 1 needs
       *[other] { $attention } need
    } the child's attention, { $unreadable } could not be read, { $ready ->
        [one] 1 is
       *[other] { $ready } are
    } ready to print.
report_written =
    wrote { $page }: { $attention ->
        [one] 1 needs
       *[other] { $attention } need
    } attention, { $unreadable } could not be read, { $ready } ready to print
report_model = Model
report_picture = What is wrong
report_todo = What to do
report_size = Size
report_print = Printing
report_unreadable = This file cannot be read: { $why }
report_ready = Ready to print.
report_no_fix = No fix found: ask the teacher.
report_size_mm = { $x_mm } × { $y_mm } × { $z_mm } mm
report_triangles =
    { $triangles ->
        [one] 1 triangle
       *[other] { $triangles } triangles
    }
report_filament = { $metres } m, { $grams } g

restore_title = Go on where you left off?
restore_text =
    { $corrections ->
        [one] printready kept 1 correction to this model when it last closed ({ $when }).
       *[other] printready kept { $corrections } corrections to this model when it last closed ({ $when }).
    }
restore_accept = Go on with them
restore_decline = Start afresh
set_aside_title = This model changed in Blocks
set_aside_text = It is not the model your corrections were made to, so printready opened it as it is now. Your corrections are kept in { $file }.
set_aside_ok = OK
report_no_pictures = No display to draw on: the pictures are left out.
report_no_slicer = PrusaSlicer is not installed: no print times.

# `printready check` on the terminal: a line per model, then a labelled line per finding.
summary_model = { $file }: { $verdict }, { $triangles ->
        [one] 1 triangle
       *[other] { $triangles } triangles
    }, { $vertices ->
        [one] 1 vertex
       *[other] { $vertices } vertices
    }, { $parts ->
        [one] 1 part
       *[other] { $parts } parts
    }, { $x_mm } x { $y_mm } x { $z_mm } mm
summary_unreadable = { $file }: cannot be read: { $why }
summary_ok = ok
summary_rejected = rejected
summary_surface = surface
summary_clean_up = clean-up
summary_connectedness = connectedness
summary_balance = balance
summary_strength = strength
summary_suggestion = suggestion
summary_warning = warning
surface_closed = closed
surface_open =
    not closed ({ $boundary_edges ->
        [one] 1 boundary edge
       *[other] { $boundary_edges } boundary edges
    }, { $nonmanifold_edges ->
        [one] 1 non-manifold edge
       *[other] { $nonmanifold_edges } non-manifold edges
    })
cleaned_duplicates =
    { $triangles ->
        [one] 1 duplicate triangle ignored
       *[other] { $triangles } duplicate triangles ignored
    }
cleaned_degenerate =
    { $triangles ->
        [one] 1 triangle whose corners weld together ignored
       *[other] { $triangles } triangles whose corners weld together ignored
    }
cleaned_sheets =
    { $triangles ->
        [one] 1 triangle in a zero-thickness sheet left out of the solid
       *[other] { $triangles } triangles in zero-thickness sheets left out of the solid
    }
cleaned_touching =
    { $triangles ->
        [one] 1 triangle where parts touch face to face, inside the solid
       *[other] { $triangles } triangles where parts touch face to face, inside the solid
    }
cleaned_reoriented =
    { $triangles ->
        [one] 1 triangle turned to match its neighbours
       *[other] { $triangles } triangles turned to match their neighbours
    }
cleaned_flipped =
    { $shells ->
        [one] 1 inside-out shell turned outward
       *[other] { $shells } inside-out shells turned outward
    }

export_rejected = not exported because the checks reject the model; --force exports it anyway
export_wrote =
    wrote { $files }: { $triangles ->
        [one] 1 triangle
       *[other] { $triangles } triangles
    }, { $x_mm } x { $y_mm } x { $z_mm } mm

# The simulator's legend (for those preparing a session) and the open day's demo.
sim_picked = Simulator: { $hands } picked
sim_right = the right hand
sim_left = the left hand
sim_both = both hands
sim_head_move = WASD: move the head
sim_head_height = Q / E: head down / up
sim_head_turn = right mouse button: turn the head
sim_pick = Tab: right hand, left hand, both
sim_hands_move = mouse: move the hands picked (both: left-right spreads them)
sim_hands_depth = wheel: hands nearer / farther
sim_hands_turn = R + mouse: turn the hands picked
sim_trigger = left mouse button: trigger
sim_grip = G: grip
sim_stick = Z / X: stick left / right (undo / redo)
sim_inspector = F1: world inspector
demo_banner = Demo: move the mouse or press a key to try it yourself
