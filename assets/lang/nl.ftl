# De woorden van printready in het Nederlands (Project Fluent). Elk bericht heeft dezelfde
# variabelen als in en.ftl; een aantal kiest zijn meervoud met een keuze ([one], *[other]).

step_import = Inladen
step_connectedness = Eén geheel
step_balance = Blijft staan
step_strength = Stevig
step_export = Opslaan

size =
    { $triangles ->
        [one] 1 driehoek
       *[other] { $triangles } driehoeken
    }, { $x_mm } x { $y_mm } x { $z_mm } mm (de hokjes zijn 10 mm)
cannot_read = { $file } kan niet worden gelezen: { $why }
loading_reading = { $file } gaat open: lezen, { $percent }%
loading_building = { $file } gaat open: aan elkaar zetten en opruimen…
import_done = Je model is ingeladen. Nu kijken we of het in één stuk wordt geprint.
import_none = Open een model om te beginnen.
working_on = Bezig met: { $steps }…
checking = even kijken…
next = Verder: { $step } ▶

# Wat de controles vonden. Naast het model in hun kleuren (de app, het klasoverzicht):
one_piece = Het wordt in één stuk geprint en staat op de bouwplaat.
nothing_to_print = Er is niets te printen: alle delen zijn te dun voor de printer.
pieces =
    { $pieces ->
        [one] Het wordt in één stuk geprint.
       *[other] Het wordt geprint als { $pieces } stukken: de rode, met een nummer, zitten los van het groene.
    }
pieces_floating =
    { $floating ->
        [one] Daarvan zweeft er één in de lucht.
       *[other] Daarvan zweven er { $floating } in de lucht.
    }
weak_joint = Het is één stuk, maar het hangt alleen aan een dun puntje of randje aan elkaar.
stands =
    { $degrees ->
        [one] Het blijft staan: je moet het { $degrees } graad kantelen voordat het omvalt.
       *[other] Het blijft staan: je moet het { $degrees } graden kantelen voordat het omvalt.
    }
falls = Het valt om: het gewicht zit { $past_mm } mm voorbij de rand waar het op staat.
wobbly =
    { $degrees ->
        [one] Het valt om bij een tikje: { $degrees } graad kantelen is al genoeg.
       *[other] Het valt om bij een tikje: { $degrees } graden kantelen is al genoeg.
    }
strong = Het is stevig: het overleeft een val van tafel, en is { $factor } keer zo sterk als nodig.
strong_nothing_hangs = Het is stevig: geen deel hangt aan een ander.
too_thin =
    { $places ->
        [one] Eén plek is te dun om te printen: { $thinnest_mm } mm (de oranje stip).
       *[other] { $places } plekken zijn te dun om te printen, de dunste { $thinnest_mm } mm (oranje stippen).
    }
breaks = Het breekt bij een val waar het rood is: het houdt maar { $percent }% van de kracht.
buckles = Het is te dun en te lang: bij een val buigt het opzij en knakt het, het houdt maar { $percent }% van de kracht.

# ... en als gewone tekst (de terminal), waar plekken in millimeters gezegd worden:
point = ({ $x_mm }; { $y_mm }; { $z_mm }) mm
pieces_apart =
    { $loose ->
        [one] Het wordt geprint als { $pieces } stukken: één zit los van het hoofddeel, op { $place }.
       *[other] Het wordt geprint als { $pieces } stukken: { $loose } zitten los van het hoofddeel, het eerste op { $place }.
    }
pieces_meet = Ze raken elkaar alleen bij { $joint }, op { $place }.
weak_joint_at = Het is één stuk, maar het hangt alleen bij { $joint } aan elkaar, op { $place }.
joint_edge = een randje
joint_point = een puntje
joint_neck = een dunne hals
tips_over = Het kantelt over de rand van { $from } tot { $to }.
tilt_wanted =
    { $degrees ->
        [one] Nodig is een kanteling van minstens { $degrees } graad.
       *[other] Nodig is een kanteling van minstens { $degrees } graden.
    }
too_thin_near =
    { $places ->
        [one] Eén plek is te dun om te printen: { $thinnest_mm } mm, bij { $place }.
       *[other] { $places } plekken zijn te dun om te printen, de dunste { $thinnest_mm } mm, bij { $place }.
    }
breaks_at = Het breekt bij een val op { $axis } = { $offset_mm } mm, bij { $place }: het houdt maar { $percent }% van de kracht.
breaks_near = Het breekt bij een val bij { $place }: het houdt maar { $percent }% van de kracht.
buckles_near = Het is te dun en te lang bij { $place }: bij een val buigt het opzij en knakt het, het houdt maar { $percent }% van de kracht. Maak het dikker of korter.
held_unjudged = Waar het van twee kanten gedragen wordt, zoals het dek van een brug, is het nog niet gecontroleerd: daarvoor is de volledige sterktetest nodig.
held_too_thin = Waar het van twee kanten gedragen wordt, zoals het dek van een brug, is het op plekken te dun om door de sterktetest gecontroleerd te worden.

seems_pieces =
    { $pieces ->
        [one] Zoals gebouwd is het één stuk; even kijken hoe het geprint wordt…
       *[other] Zoals gebouwd is het { $pieces } stukken; even kijken hoe het geprint wordt…
    }
seems_to_stand = Het lijkt te blijven staan; even kijken met zijn echte gewicht…
seems_to_fall = Het lijkt om te vallen; even kijken met zijn echte gewicht…
checking_strength = Het wordt nog nauwkeuriger bekeken…

fix_it = Repareer het
looking_for_fixes = oplossingen zoeken…
fix_strut = Maak stuk { $number } aan de rest vast met een steun van { $length_mm } mm: { $piece }
fix_pedestal = Zet het op een voetstuk van { $height_mm } mm
fix_flatten = Maak de onderste { $percent }% plat als voet
fix_reinforce = Zet een steun van { $thickness_mm } mm dik door de zwakke plek
fix_stiffen = Zet een steun van { $thickness_mm } mm dik langs het dunne stuk
fix_thicken = Maak de dunne wand { $by_mm } mm dikker

piece_floating = het zweeft { $place } en is { $size_mm } mm groot
piece_standing = het staat los { $place } en is { $size_mm } mm groot
place = { $height } { $side }
place_high = hoog
place_halfway = halverwege
place_low = laag
side_left = links
side_right = rechts
side_front = vooraan
side_back = achteraan
side_middle = in het midden

why_join_floating = Stuk { $number } zweeft in de lucht: de printer kan het daar niet printen, er is niets onder.
why_join_apart = Stuk { $number } staat los: het komt als een eigen stuk van de bouwplaat.
why_pedestal = Het zou omvallen: een voetstuk van { $height_mm } mm onder het hele model laat het staan.
why_flatten = Het zou omvallen: de onderste { $percent }% van zijn hoogte plat maken geeft het een voet om op te staan.
why_hold = Het zou breken bij een val waar het het dunst is: een steun van { $thickness_mm } mm dik en { $length_mm } mm lang erdoor houdt het heel.
why_hold_more = Het zou breken bij een val waar het het dunst is: een steun van { $thickness_mm } mm dik en { $length_mm } mm lang erdoor maakt het sterker, maar nog niet sterk genoeg.
why_stiffen = Het is te dun en te lang en zou bij een val opzij buigen en knakken: een steun van { $thickness_mm } mm dik en { $length_mm } mm lang erlangs houdt het heel.
why_stiffen_more = Het is te dun en te lang en zou bij een val opzij buigen en knakken: een steun van { $thickness_mm } mm dik en { $length_mm } mm lang erlangs maakt het stijver, maar nog niet stijf genoeg.
why_thicken = Een wand is { $wall_mm } mm dun, te dun om te printen: { $by_mm } mm dikker maken laat hem printen.
why_thicken_more = Een wand is { $wall_mm } mm dun, te dun om te printen: { $by_mm } mm dikker maken helpt, maar een deel blijft te dun.

give_it_a_foot = Geef het een voet
pedestal = voetstuk
flatten_bottom = onderkant plat
do_it = Doen

test_balance = Probeer het: laat los
sim_watch = Kijk…
sim_fell =
    { $degrees ->
        [one] Het viel om en ligt { $degrees } graad scheef.
       *[other] Het viel om en ligt { $degrees } graden scheef.
    }
sim_stands = Het blijft staan.
sim_nudged =
    { $degrees ->
        [one] Het helde { $degrees } graad over, bijna om, en ging weer rechtop staan.
       *[other] Het helde { $degrees } graden over, bijna om, en ging weer rechtop staan.
    }
sim_again = Nog eens
sim_nudge = Geef het een duwtje
sim_close = Zet het terug

look_inside = Kijk erin: snijd het model door
cut_flat = plat
cut_side = van links naar rechts
cut_front = van voor naar achter
cut_where = waar
cut_holds = De snede is { $area_mm2 } mm² plastic; hier houdt het { $factor } keer wat een val erop zet.
cut_weak = De snede is { $area_mm2 } mm² plastic; hier houdt het maar { $percent }% van wat een val erop zet.
cut_free = De snede is { $area_mm2 } mm² plastic; aan een snede in deze richting hangt niets.

tool = Gereedschap:
tool_strut = Steun
tool_thicken = Dikker
tool_delete = Stuk weg
hint_strut = druk op het model, sleep naar waar de steun moet eindigen, laat los
hint_thicken = houd de knop op een dunne plek: hoe langer, hoe dikker
hint_delete = klik op een stuk om het weg te halen
undo = ⟲ Terug
redo = ⟳ Opnieuw
refused = Dat lukte niet: { $why }

too_many_triangles = het heeft { $triangles } driehoeken, meer dan de { $limit } waarmee de app tegelijk werkt; maak het eenvoudiger in Blocks, of controleer het met `printready check`, dat geen grens heeft
at_line = regel { $line }: { $problem }
problem_cannot_open = het bestand gaat niet open: { $why }
problem_cannot_read = het bestand kan niet gelezen worden: { $why }
problem_folder = dit is een map, geen modelbestand
problem_too_large = het bestand is { $size_gb } GB; printready opent modellen tot { $limit_gb } GB
problem_unknown_type = printready leest .obj-, .stl-, .ply-, .3mf-, .gltf- en .glb-bestanden, en dit is geen van die
problem_empty = het bestand is leeg
problem_no_triangles = het bestand heeft geen driehoeken
problem_zero_area = elke driehoek van het bestand is plat als een lijn
problem_not_text = binaire gegevens: dit is geen { $format }-tekstbestand
problem_unreadable = dit is geen leesbaar { $format }-bestand
problem_too_short =
    { $bytes ->
        [one] te kort voor een STL-bestand (1 byte)
       *[other] te kort voor een STL-bestand ({ $bytes } bytes)
    }
problem_truncated =
    { $triangles ->
        [one] geen STL-bestand, of een afgebroken: het zegt 1 driehoek te hebben, maar is daar te kort voor
       *[other] geen STL-bestand, of een afgebroken: het zegt { $triangles } driehoeken te hebben, maar is daar te kort voor
    }
problem_number_count =
    { $needed ->
        [one] een { $element } heeft 1 getal nodig, deze heeft er { $found }
       *[other] een { $element } heeft { $needed } getallen nodig, deze heeft er { $found }
    }
problem_not_a_number = '{ $text }' in een { $element } is geen getal
problem_not_finite = een { $element } heeft de coördinaat '{ $text }', die geen eindig getal is
problem_few_corners = een { $element } heeft minstens 3 hoeken nodig, deze heeft er { $found }
problem_not_an_index = vlakhoek '{ $text }' is geen hoekpuntnummer
problem_bad_reference = een { $element } verwijst naar { $target } { $index }, maar het bestand heeft er { $count }
problem_missing = { $element } { $number } heeft geen '{ $field }'
problem_missing_object = het bestand plaatst object { $id }, dat er niet in zit
problem_too_deep =
    { $levels ->
        [one] de delen zitten meer dan 1 laag diep in elkaar
       *[other] de delen zitten meer dan { $levels } lagen diep in elkaar
    }
problem_too_many =
    { $objects ->
        [one] de delen plaatsen meer dan 1 object
       *[other] de delen plaatsen meer dan { $objects } objecten
    }
problem_buffer_missing = de gegevens { $buffer } van het glTF-bestand staan in { $file }, dat niet gelezen kan worden: { $why }
problem_buffer_not_looked_for = de gegevens { $buffer } van het glTF-bestand staan in { $file }, waar niet naar gezocht is
problem_buffer_not_in_glb = het GLB-bestand heeft geen gegevensblok, maar zegt dat zijn gegevens daar staan
problem_buffer_unreadable = de gegevens { $buffer } van het glTF-bestand zijn niet leesbaar geschreven
problem_buffer_too_short =
    { $needed ->
        [one] de gegevens { $buffer } van het glTF-bestand horen 1 byte te hebben, maar hebben er { $found }
       *[other] de gegevens { $buffer } van het glTF-bestand horen { $needed } bytes te hebben, maar hebben er { $found }
    }
problem_accessor_out_of_range =
    { $length ->
        [one] lijst { $accessor } van het glTF-bestand leest tot byte { $end } van gegevens met 1 byte
       *[other] lijst { $accessor } van het glTF-bestand leest tot byte { $end } van gegevens met { $length } bytes
    }
problem_accessor_positions = lijst { $accessor } van het glTF-bestand hoort hoekposities te bevatten, elk als drie kommagetallen
problem_accessor_indices = lijst { $accessor } van het glTF-bestand hoort hoeknummers te bevatten, als hele getallen
problem_accessor_sparse = lijst { $accessor } van het glTF-bestand is een dunne lijst, en die leest printready niet
element_vertex = hoekpunt
element_texture_coordinate = textuurcoördinaat
element_normal = normaal
element_colour = kleur
element_face = vlak
element_facet = facet
element_triangle = driehoek
element_object = object
trouble_not_found = dat bestand of die map bestaat niet
trouble_no_permission = printready mag dat niet
trouble_disk_full = de schijf is vol
trouble_other = de computer stond het niet toe
warning_comma_decimals = getallen gebruiken een komma als decimaalteken; gelezen als punten
warning_materials_not_looked_for = materiaalbestand { $file } niet gezocht: de kleuren blijven grijs
warning_materials_unread = materiaalbestand { $file } niet gelezen ({ $why }): de kleuren blijven grijs
warning_materials_not_a_file = materiaalbestand { $file } is geen bestand: de kleuren blijven grijs
warning_materials_too_large = materiaalbestand { $file } is { $bytes } bytes, groter dan een materiaalbestand ooit is: de kleuren blijven grijs
warning_materials_broken = materiaalbestand { $file } is kapot ({ $why }): de kleuren blijven grijs
warning_materials_unreadable = materiaalbestand { $file } is niet als materiaalbestand te lezen: de kleuren blijven grijs
refused_nothing_there = daar is geen deel van het model
refused_last_piece = het laatste stuk kan niet weg
refused_too_small = het is te klein om te maken
refused_flatten = maak meer dan niets en minder dan alles plat
refused_strut_ends = een steun heeft twee verschillende uiteinden nodig: sleep van de ene plek naar de andere
export_cannot_write = { $file } kan niet geschreven worden: { $why }
export_empty = het model heeft niets stevigs om te printen
export_union_failed = de stukken konden niet één geheel worden
export_failed = er ging iets mis bij het bewaren

ready = Alles is in orde: je model kan geprint worden.
save = Bewaar { $name } voor de printer
saving = bewaren…
saved = { $name } bewaard in { $folder }
not_saved = Niet bewaard: { $why }
# Wat het bewaren voor de printer herstelde, in het paneel en op de terminal.
repaired_holes =
    { $holes ->
        [one] 1 gat in het oppervlak gedicht
       *[other] { $holes } gaten in het oppervlak gedicht
    }
repaired_gaps =
    { $pairs ->
        [one] 1 paar stukken dat een haar uit elkaar stond vastgemaakt
       *[other] { $pairs } paren stukken die een haar uit elkaar stonden vastgemaakt
    }
repaired_specks =
    { $specks ->
        [one] 1 kruimel te klein om te printen weggelaten
       *[other] { $specks } kruimels te klein om te printen weggelaten
    }
repaired_hollows =
    { $hollows ->
        [one] 1 holte die binnenin dicht zat opgevuld
       *[other] { $hollows } holtes die binnenin dicht zaten opgevuld
    }
teacher = Voor de leraar
teacher_warning = De controles keuren dit model af: de print kan in stukken komen, omvallen of breken.
export_anyway = Toch opslaan

models = Modellen
no_models = Geen modellen gevonden: open er een met printready MODEL, of noem de map van de klas met --models MAP.
models_search = Zoek op naam
models_none_match = Geen model heeft dat in zijn naam.
models_autosaves = Automatisch bewaard door Blocks
models_not_checked = nog niet gecontroleerd: open het om het te controleren
just_now = zojuist
minutes_ago = { $minutes } min geleden
hours_ago = { $hours } uur geleden
days_ago =
    { $days ->
        [one] 1 dag geleden
       *[other] { $days } dagen geleden
    }

language_code = nl
report_title = Klasoverzicht: klaar om te printen?
report_summary =
    { $models ->
        [one] 1 model
       *[other] { $models } modellen
    } uit { $folders }, geprint op { $size_mm } mm lang: { $attention ->
        [one] 1 heeft
       *[other] { $attention } hebben
    } aandacht van het kind nodig, { $unreadable ->
        [one] 1 kon
       *[other] { $unreadable } konden
    } niet gelezen worden, { $ready ->
        [one] 1 is
       *[other] { $ready } zijn
    } klaar om te printen.
report_written =
    { $page } geschreven: { $attention ->
        [one] 1 heeft
       *[other] { $attention } hebben
    } aandacht nodig, { $unreadable ->
        [one] 1 kon
       *[other] { $unreadable } konden
    } niet gelezen worden, { $ready } klaar om te printen
report_model = Model
report_picture = Wat er mis is
report_todo = Wat te doen
report_size = Grootte
report_print = Printen
report_unreadable = Dit bestand kan niet gelezen worden: { $why }
report_ready = Klaar om te printen.
report_no_fix = Geen oplossing gevonden: vraag het de leraar.
report_size_mm = { $x_mm } × { $y_mm } × { $z_mm } mm
report_triangles =
    { $triangles ->
        [one] 1 driehoek
       *[other] { $triangles } driehoeken
    }
report_filament = { $metres } m, { $grams } g

restore_title = Verder waar je was?
restore_text =
    { $corrections ->
        [one] printready bewaarde 1 verbetering aan dit model toen het laatst sloot ({ $when }).
       *[other] printready bewaarde { $corrections } verbeteringen aan dit model toen het laatst sloot ({ $when }).
    }
restore_accept = Ga ermee verder
restore_decline = Begin opnieuw
set_aside_title = Dit model is veranderd in Blocks
set_aside_text = Het is niet meer het model waar je verbeteringen bij horen, dus printready opent het zoals het nu is. Je verbeteringen zijn bewaard in { $file }.
set_aside_ok = Oké
report_no_pictures = Geen scherm om op te tekenen: de plaatjes ontbreken.
report_no_slicer = PrusaSlicer is niet geïnstalleerd: geen printtijden.

# `printready check` op de terminal: een regel per model, dan een regel met een kopje per bevinding.
summary_model = { $file }: { $verdict }, { $triangles ->
        [one] 1 driehoek
       *[other] { $triangles } driehoeken
    }, { $vertices ->
        [one] 1 hoekpunt
       *[other] { $vertices } hoekpunten
    }, { $parts ->
        [one] 1 deel
       *[other] { $parts } delen
    }, { $x_mm } x { $y_mm } x { $z_mm } mm
summary_unreadable = { $file }: kan niet gelezen worden: { $why }
summary_ok = goed
summary_rejected = afgekeurd
summary_surface = oppervlak
summary_clean_up = opgeruimd
summary_connectedness = samenhang
summary_balance = evenwicht
summary_strength = sterkte
summary_suggestion = voorstel
summary_warning = waarschuwing
surface_closed = gesloten
surface_open =
    niet gesloten ({ $boundary_edges ->
        [one] 1 open rand
       *[other] { $boundary_edges } open randen
    }, { $nonmanifold_edges ->
        [one] 1 vertakte rand
       *[other] { $nonmanifold_edges } vertakte randen
    })
cleaned_duplicates =
    { $triangles ->
        [one] 1 dubbele driehoek genegeerd
       *[other] { $triangles } dubbele driehoeken genegeerd
    }
cleaned_degenerate =
    { $triangles ->
        [one] 1 driehoek waarvan de hoeken samenvallen genegeerd
       *[other] { $triangles } driehoeken waarvan de hoeken samenvallen genegeerd
    }
cleaned_sheets =
    { $triangles ->
        [one] 1 driehoek in een vlak zonder dikte buiten het massieve model gelaten
       *[other] { $triangles } driehoeken in vlakken zonder dikte buiten het massieve model gelaten
    }
cleaned_touching =
    { $triangles ->
        [one] 1 driehoek waar delen vlak tegen elkaar liggen, binnen het massieve model
       *[other] { $triangles } driehoeken waar delen vlak tegen elkaar liggen, binnen het massieve model
    }
cleaned_reoriented =
    { $triangles ->
        [one] 1 driehoek omgedraaid zodat hij bij zijn buren past
       *[other] { $triangles } driehoeken omgedraaid zodat ze bij hun buren passen
    }
cleaned_flipped =
    { $shells ->
        [one] 1 binnenstebuiten schil naar buiten gekeerd
       *[other] { $shells } binnenstebuiten schillen naar buiten gekeerd
    }

export_rejected = niet opgeslagen omdat de controles het model afkeuren; met --force wordt het toch opgeslagen
export_wrote =
    { $files } geschreven: { $triangles ->
        [one] 1 driehoek
       *[other] { $triangles } driehoeken
    }, { $x_mm } x { $y_mm } x { $z_mm } mm

# De legenda van de simulator (voor wie een les voorbereidt) en de demo op de open dag.
sim_picked = Simulator: { $hands } gekozen
sim_right = de rechterhand
sim_left = de linkerhand
sim_both = beide handen
sim_head_move = WASD: hoofd verplaatsen
sim_head_height = Q / E: hoofd omlaag / omhoog
sim_head_turn = rechter muisknop: hoofd draaien
sim_pick = Tab: rechterhand, linkerhand, beide
sim_hands_move = muis: gekozen handen verplaatsen (beide: links-rechts spreidt ze)
sim_hands_depth = muiswiel: handen dichterbij / verder weg
sim_hands_turn = R + muis: gekozen handen draaien
sim_trigger = linker muisknop: trekker
sim_grip = G: grijpen
sim_stick = Z / X: stick naar links / rechts (ongedaan maken / opnieuw)
sim_inspector = F1: wereldinspector
demo_banner = Demo: beweeg de muis of druk op een toets om het zelf te proberen
