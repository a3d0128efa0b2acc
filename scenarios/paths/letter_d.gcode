; The outline of a capital D, 160 mm tall: the G-code test drawing.
; Millimetres, absolute coordinates; the program's origin is placed at
; trajectory.center by the scenario.
G21 G90
G0 X-50 Y-80            ; to the bottom of the stem
G1 X-50 Y80 F6000       ; up the stem at 100 mm/s
G1 X0 Y80               ; along the top
G2 X0 Y-80 I0 J-80      ; the bowl: a clockwise half circle of radius 80 mm
G1 X-50 Y-80            ; back along the bottom
G0 X0 Y0                ; home
M2
