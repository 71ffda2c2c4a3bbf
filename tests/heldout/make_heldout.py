#!/usr/bin/env python3
# make_heldout.py - how the held-out field's point lists were written (issue 13).
# The entries were designed by hand, each in one student's habit, and tuned only
# against entries/, the house muscle and each other; never against anything
# `tow design` produced. Rerunning this rewrites tests/heldout/*.msl identically.
import os, math
D=os.path.dirname(os.path.abspath(__file__))
def fmt(x): 
    s=('%.6f'%x).rstrip('0').rstrip('.')
    return s if s not in ('','-0') else '0'
def trainpts(P, duty, t0=0.0, t1=1.0, level=1.0, low=0.0, phase=0.0, dutyf=None):
    pts=[(0.0, low)]
    k=0
    while True:
        on=t0+phase+k*P
        if on>=t1-1e-9: break
        d = dutyf(on) if dutyf else duty
        off=on+d*P
        if on<=1e-12: pts[0]=(0.0,level)
        else: pts.append((on,level))
        if off<1.0-1e-9: pts.append((min(off,t1) if off<t1 else off,low))
        k+=1
    return pts
def block(pts, per_line=1):
    return '\n'.join('(%s, %s)'%(fmt(t),fmt(u)) for t,u in pts)
def integ_step(pts):
    s=0
    for i,(t,u) in enumerate(pts):
        t2=pts[i+1][0] if i+1<len(pts) else 1.0
        s+=max(0,min(1,u))*(min(t2,1)-t)
    return s
def w(name, text): open(os.path.join(D,name+'.msl'),'w').write(text)
HEAD='''begindynamicparameters
timescale
activation_timeconstant
deactivation_timeconstant
enddynamicparameters
'''
# 1 metronome with defines
p=trainpts(0.033,0.48)
w('hx01_metronome', f'''/* hx01_metronome: "a metronome at 30 Hz".
   A student who read the activation equations: full pulses every 33 ms,
   on 48 % of each period, from the first millisecond to the last.
   Body at the volume and power corner with a 5.5 cm fiber. */
#define L0 0.055
#define SIGMA 35
#define VOLUME 100
#define VMAX 5
{HEAD}
beginmuscle metronome
beginpoints
0.0 0.0 0.0 segment ground
0.3 0.0 0.0 segment block
endpoints
max_force {{ VOLUME * SIGMA / (L0 * 100) - 0.01 }}
optimal_fiber_length L0
tendon_slack_length 0.2415
pennation_angle 0.0
timescale {{ 1.0 / VMAX }}
activation_timeconstant 0.011
deactivation_timeconstant 0.049
muscle_model 7
excitation_format step_function
beginexcitation time
{block(p)}
endexcitation
endmuscle
''')
print('hx01', integ_step(p))
# 2 spline wave: knots every 12.5 ms alternating 1,0 starting 1 -> cubic overshoot clamps
pts=[]
n=80
for k in range(n+1):
    t=k/ n
    pts.append((t, 1.0 if k%2==0 else 0.0))
w('hx02_spline_wave', f'''/* hx02_spline_wave: a smooth oscillation. The student let SIMM's natural
   cubic spline through alternating 0 and 1 knots (every 12.5 ms) make the
   pulse train; the engine clamps the overshoot to [0, 1], and the rules
   measure the integral of what is simulated. Short fiber, corner body. */
{HEAD}
beginmuscle spline_wave
beginpoints
0.0 0.0 0.0 segment ground
0.3 0.0 0.0 segment block
endpoints
max_force 698
optimal_fiber_length 0.05
tendon_slack_length 0.244
pennation_angle 0
timescale 0.2
activation_timeconstant 0.010
deactivation_timeconstant 0.048
excitation_format natural_cubic
beginexcitation time
{block(pts)}
endexcitation
endmuscle
''')
# 3 triangle wave linear, period 40 ms: linear 0->1->0
pts=[]
P=0.04
k=0
while k*P<=1.0+1e-9:
    pts.append((k*P,0.0)); 
    if k*P+P/2<=1.0: pts.append((k*P+P/2,1.0))
    k+=1
w('hx03_triangle', f'''/* hx03_triangle: linear ramps up and down, a triangle wave of 40 ms.
   Half the excitation budget, spread evenly; a 6 cm fiber, 8 degrees of
   pennation "for a bit more force along the tendon". */
{HEAD}
beginmuscle triangle
beginpoints
0.0 0.0 0.0 segment ground
0.3 0.0 0.0 segment block
endpoints
muscle_model 7
max_force 583
optimal_fiber_length 0.06
tendon_slack_length 0.236
pennation_angle 8
timescale 0.2
activation_timeconstant 0.012
deactivation_timeconstant 0.052
excitation_format linear
beginexcitation time
{block(pts)}
endexcitation
endmuscle
''')
# 4 doublets
p=[(0.0,1.0)]
t=0.0
while t<1.0-1e-9:
    for (dt,u) in [(0.007,0.0),(0.010,1.0),(0.017,0.0),(0.030,1.0)]:
        if t+dt<1.0-1e-9: p.append((round(t+dt,6),u))
    t+=0.030
print('hx04', integ_step(p))
w('hx04_doublets', f'''/* hx04_doublets: motor-unit doublets. Every 30 ms two 7 ms bursts 3 ms
   apart, then 13 ms off (47 % on), on a 5.4 cm fiber at the corner. */
{HEAD}
beginmuscle doublets
beginpoints
0 0 0 segment ground
0.3 0 0 segment block
endpoints
muscle_model 7
max_force 648
optimal_fiber_length 0.054
tendon_slack_length 0.2405
pennation_angle 0
timescale 0.2
activation_timeconstant 0.01
deactivation_timeconstant 0.05
excitation_format step_function
beginexcitation time
{block(p)}
endexcitation
endmuscle
''')
def body(name, hdr, F0, l0, lsT, alpha, ts, ta, td, fmtname, pts, extra='', model=True):
    return f'''{hdr}
{HEAD}
beginmuscle {name}
beginpoints
0 0 0 segment ground
0.3 0 0 segment block
endpoints
{"muscle_model 7" if model else ""}
max_force {F0}
optimal_fiber_length {l0}
tendon_slack_length {lsT}
pennation_angle {alpha}
timescale {ts}
activation_timeconstant {ta}
deactivation_timeconstant {td}
{extra}excitation_format {fmtname}
beginexcitation time
{block(pts)}
endexcitation
endmuscle
'''
# 5 again
p=[(0.0,1.0)]
for x in trainpts(0.025,0.42,t0=0.145):
    if x[0]>0: p.append(x)
p.insert(1,(0.12,0.0))
print('hx05', integ_step(p))
w('hx05_early_hold', body('early_hold','''/* hx05_early_hold: take the middle first. Fully on for 120 ms to win the
   first pull, then a thinner 25 ms train holds the ground. 5.2 cm fiber. */''',
  673, 0.052, 0.243, 0, 0.2, 0.01, 0.045, 'step_function', p))
# 6 pennate
p=trainpts(0.02,0.5)
w('hx06_pennate', body('pennate','''/* hx06_pennate: a pennate body (22 degrees), 6 cm fibers at the volume
   limit, the classic 20 ms half-duty train. */''', 583.3, 0.06, 0.232, 22, 0.2, 0.01, 0.05,'step_function', p))
# 7 long fiber
p=trainpts(0.02,0.5)
w('hx07_long_fiber', body('long_fiber','''/* hx07_long_fiber: long 12 cm fibers ("more range before the force-length
   curve drops"), F0 and vmax at the volume/power corner, a 20 ms train. */''', 291.6, 0.12, 0.176, 0, 0.2, 0.01, 0.05,'step_function', p))
# 8 fast fiber vmax 8
p=trainpts(0.02,0.5)
w('hx08_fast_fiber', body('fast_fiber','''/* hx08_fast_fiber: speed over strength. vmax 8 l0/s, so the power limit
   caps F0 at 437 N on a 5 cm fiber; a 20 ms half-duty train. */''', 437.4, 0.05, 0.246, 0, 0.125, 0.01, 0.05,'step_function', p))
# 9 slow time constants
p=trainpts(0.03,0.48)
w('hx09_slow_twitch', body('slow_twitch','''/* hx09_slow_twitch: the slowest legal time constants (20 ms / 60 ms),
   30 ms pulses, 48 % on; 5 cm fiber at the corner. */''', 699, 0.05, 0.245, 0, 0.2, 0.02, 0.06,'step_function', p))
# 10 constant half corner
w('hx10_steady_corner', body('steady_corner','''/* hx10_steady_corner: the careful student with a constant excitation of
   one half all match, on the strongest legal short body. */''', 699.9, 0.05, 0.245, 0, 0.2, 0.015, 0.05,'step_function', [(0,0.5)]))
# 11 bang bang 200 ms
p=trainpts(0.2,0.5,phase=0.0)
w('hx11_bang_bang', body('bang_bang','''/* hx11_bang_bang: five long on/off cycles (100 ms on, 100 ms off). */''', 650, 0.053, 0.244, 0, 0.2, 0.01, 0.05,'step_function', p))
# 12 function syntax, defaultmuscle, max_contraction_velocity
p=trainpts(0.012,0.49)
pts='\n'.join('(%s, %s)'%(fmt(t),fmt(u)) for t,u in p)
w('hx12_simm_functions', f'''/* hx12_simm_functions: written the way newer SIMM files are: the
   excitation is a named step function, the model values come from
   defaultmuscle, and the speed is given as max_contraction_velocity.
   A fast 12 ms train, 49 % on. */
begindynamicparameters
activation_timeconstant
deactivation_timeconstant
enddynamicparameters

beginmuscle defaultmuscle
muscle_model 7
activation_timeconstant 0.01
deactivation_timeconstant 0.05
endmuscle

beginmuscle simm_functions
beginpoints
0 0 0 segment ground
0.3 0 0 segment block
endpoints
max_force 695
optimal_fiber_length 0.0503
tendon_slack_length 0.2425
pennation_angle 0.0
max_contraction_velocity 5
excitation f7(time)
endmuscle

beginstepfunction f7
{pts}
endstepfunction
''')
# 13 two level: 1.0 / 0.3 with period 20ms, d=0.2857 -> mean 0.5; use d=0.28
p=trainpts(0.02,0.28,level=1.0,low=0.3)
print('hx13', integ_step(p))
w('hx13_two_level', f'''/* hx13_two_level: never fully off. Pulses to 1 every 20 ms over a floor
   of 0.3 ("keep the fiber primed"): 28 % on, the rest at the floor. */
begindynamicparameters
timescale
activation_timeconstant
deactivation_timeconstant
enddynamicparameters
beginmuscle two_level
beginpoints
0 0 0 segment ground
0.3 0 0 segment block
endpoints
muscle_model 7
max_force 690
optimal_fiber_length 0.0507
tendon_slack_length 0.244
pennation_angle 0
timescale 0.2
activation_timeconstant 0.010
deactivation_timeconstant 0.050
excitation_format step_function
beginexcitation time
{block(p)}
endexcitation
endmuscle
''')
# 14 ramped train, duty rising 0.25 -> 0.75, period 16 ms, long tendon
p=trainpts(0.016,None,dutyf=lambda t:0.25+0.5*t)
print('hx14', integ_step(p))
w('hx14_crescendo', f'''/* hx14_crescendo: a 16 ms train whose duty grows from 25 % to 75 %
   over the match, on a 5 cm fiber with a longer tendon (25.3 cm). */
begindynamicparameters
timescale
activation_timeconstant
deactivation_timeconstant
enddynamicparameters
beginmuscle crescendo
beginpoints
0 0 0 segment ground
0.3 0 0 segment block
endpoints
muscle_model 7
max_force 700
optimal_fiber_length 0.05
tendon_slack_length 0.253
pennation_angle 0
timescale 0.2
activation_timeconstant 0.010
deactivation_timeconstant 0.049
excitation_format step_function
beginexcitation time
{block(p)}
endexcitation
endmuscle
''')
