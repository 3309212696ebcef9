<?xml version="1.0"?>
<!--
  The scripted pilots of the kss747 flown scenarios, as JSBSim system channels (part of the
  kss747 project, MIT licence; the gains, rationale and units are documented in
  kss747/aircraft/pilots.py, which sets the kss/ref/* trim references, kss/t0 and the
  kss/scn/*, kss/use/* and kss/sense/* switches before the first step).
  Everything runs inside JSBSim's FCS, before the aircraft's own flight_control channel, once
  per 1/120 s step: the state (attitude, rates, speeds) is the step's propagated one, the
  auxiliary values (wow) those of the step before. Units: SI (m, m/s, rad) in kss/*.
  Channels run only while their execute property is non-zero; a loop's integral runs only
  while the loop runs (as a pilot who is not using a loop does not wind it up).
-->
<system name="kss747-pilots">
  <property value="0">kss/on</property>
  <property value="0">kss/t0</property>
  <property value="0">kss/scn/roll</property>
  <property value="0">kss/scn/takeoff</property>
  <property value="0">kss/scn/touchdown</property>
  <property value="0">kss/ref/theta</property>
  <property value="0">kss/ref/h</property>
  <property value="0">kss/ref/hdot</property>
  <property value="0">kss/ref/v</property>
  <property value="0">kss/ref/throttle</property>
  <property value="0">kss/ref/gear-touch</property>
  <property value="0">kss/cmd/phi</property>
  <property value="0">kss/cmd/hdot</property>
  <property value="0">kss/cmd/theta</property>
  <property value="0">kss/use/bank</property>
  <property value="0">kss/use/coordinate</property>
  <property value="0">kss/use/heading</property>
  <property value="0">kss/use/altitude</property>
  <property value="0">kss/use/climb</property>
  <property value="0">kss/use/pitch</property>
  <property value="0">kss/use/speed</property>
  <property value="0">kss/use/turn</property>
  <property value="0">kss/sense/t</property>
  <property value="0">kss/sense/h</property>
  <property value="0">kss/sense/hdot</property>
  <property value="0">kss/sense/v</property>

  <!-- the senses, each computed only while a channel that reads it can run
       (pilots.engage sets kss/sense/*) -->
  <channel name="kss-sense-t" execute="kss/sense/t">
    <fcs_function name="kss/t">
      <function><difference><property>simulation/sim-time-sec</property>
        <property>kss/t0</property></difference></function>
    </fcs_function>
  </channel>
  <channel name="kss-sense-h" execute="kss/sense/h">
    <fcs_function name="kss/h">
      <function><product><property>position/h-agl-ft</property><value>0.3048</value>
      </product></function>
    </fcs_function>
  </channel>
  <channel name="kss-sense-hdot" execute="kss/sense/hdot">
    <fcs_function name="kss/hdot">
      <function><product><property>velocities/h-dot-fps</property><value>0.3048</value>
      </product></function>
    </fcs_function>
  </channel>
  <channel name="kss-sense-v" execute="kss/sense/v">
    <fcs_function name="kss/v">
      <function><product><property>velocities/vc-kts</property>
        <value>0.51444444444444444</value></product></function>
    </fcs_function>
  </channel>

  <!-- roll: aileron +0.3 from 2 s to 6 s, everything else at trim -->
  <channel name="kss-roll" execute="kss/scn/roll">
    <switch name="kss/roll/aileron">
      <default value="0"/>
      <test logic="AND" value="0.3">
        kss/t ge 2.0
        kss/t lt 6.0
      </test>
      <output>fcs/aileron-cmd-norm</output>
    </switch>
  </channel>

  <!-- turn: bank command 0 -> 30 deg at 3 deg/s from 2 s -->
  <channel name="kss-turn" execute="kss/use/turn">
    <fcs_function name="kss/turn/phi">
      <function><product><value>0.017453292519943295</value>
        <max><min><product><value>3.0</value><difference><property>kss/t</property>
          <value>2.0</value></difference></product><value>30.0</value></min>
          <value>0.0</value></max></product></function>
      <output>kss/cmd/phi</output>
    </fcs_function>
  </channel>

  <!-- takeoff: thrust idle -> full over 1-4 s, brakes off at 3 s, rotate at 150 kt -->
  <channel name="kss-takeoff" execute="kss/scn/takeoff">
    <fcs_function name="kss/takeoff/throttle">
      <function><max><min><quotient><difference><property>kss/t</property><value>1.0</value>
        </difference><value>3.0</value></quotient><value>1.0</value></min><value>0.0</value>
      </max></function>
      <output>fcs/throttle-cmd-norm[0]</output>
      <output>fcs/throttle-cmd-norm[1]</output>
      <output>fcs/throttle-cmd-norm[2]</output>
      <output>fcs/throttle-cmd-norm[3]</output>
    </fcs_function>
    <fcs_function name="kss/takeoff/brake">
      <function><lt><property>kss/t</property><value>3.0</value></lt></function>
      <output>fcs/left-brake-cmd-norm</output>
      <output>fcs/right-brake-cmd-norm</output>
    </fcs_function>
    <fcs_function name="kss/takeoff/on-ground">
      <function><property>gear/wow</property></function>
      <output>kss/use/heading</output>
    </fcs_function>
    <fcs_function name="kss/takeoff/airborne">
      <function><difference><value>1.0</value><property>gear/wow</property></difference>
      </function>
      <output>kss/use/coordinate</output>
    </fcs_function>
    <fcs_function name="kss/takeoff/t-rotate">
      <function><ifthen>
        <and><eq><property>kss/takeoff/rotating</property><value>0</value></eq>
          <gt><property>kss/v</property><value>77.16666666666667</value></gt></and>
        <property>kss/t</property><property>kss/takeoff/t-rotate</property>
      </ifthen></function>
    </fcs_function>
    <fcs_function name="kss/takeoff/rotating">
      <function><max><property>kss/takeoff/rotating</property>
        <gt><property>kss/v</property><value>77.16666666666667</value></gt></max></function>
      <output>kss/use/pitch</output>
    </fcs_function>
    <fcs_function name="kss/takeoff/theta">
      <function><product><value>0.017453292519943295</value>
        <min><value>12.0</value><product><value>2.5</value><difference>
          <property>kss/t</property><property>kss/takeoff/t-rotate</property></difference>
        </product></min></product></function>
      <output>kss/cmd/theta</output>
    </fcs_function>
    <fcs_function name="kss/takeoff/gear">
      <function><ifthen><gt><property>kss/h</property><value>15.0</value></gt>
        <value>0.0</value><property>gear/gear-cmd-norm</property></ifthen></function>
      <output>gear/gear-cmd-norm</output>
    </fcs_function>
  </channel>

  <!-- touchdown: approach on the trim sink rate and speed, flare below 25 m, roll-out -->
  <channel name="kss-touchdown" execute="kss/scn/touchdown">
    <fcs_function name="kss/td/h">
      <function><difference><property>kss/h</property><property>kss/ref/gear-touch</property>
      </difference></function>
    </fcs_function>
    <fcs_function name="kss/td/t-touch">
      <function><ifthen>
        <and><eq><property>kss/td/touched</property><value>0</value></eq>
          <property>gear/wow</property></and>
        <property>kss/t</property><property>kss/td/t-touch</property></ifthen></function>
    </fcs_function>
    <fcs_function name="kss/td/theta-touch">
      <function><ifthen>
        <and><eq><property>kss/td/touched</property><value>0</value></eq>
          <property>gear/wow</property></and>
        <property>attitude/theta-rad</property><property>kss/td/theta-touch</property>
      </ifthen></function>
    </fcs_function>
    <fcs_function name="kss/td/touched">
      <function><max><property>kss/td/touched</property><property>gear/wow</property></max>
      </function>
      <output>kss/use/heading</output>
    </fcs_function>
    <fcs_function name="kss/td/airborne">
      <function><difference><value>1.0</value><property>kss/td/touched</property>
      </difference></function>
      <output>kss/use/coordinate</output>
    </fcs_function>
    <fcs_function name="kss/td/approach">
      <function><and><eq><property>kss/td/touched</property><value>0</value></eq>
        <gt><property>kss/td/h</property><value>25.0</value></gt></and></function>
      <output>kss/use/climb</output>
      <output>kss/use/speed</output>
    </fcs_function>
    <fcs_function name="kss/td/flare">
      <function><and><eq><property>kss/td/touched</property><value>0</value></eq>
        <le><property>kss/td/h</property><value>25.0</value></le></and></function>
    </fcs_function>
    <fcs_function name="kss/td/since">
      <function><difference><property>kss/t</property><property>kss/td/t-touch</property>
      </difference></function>
    </fcs_function>
    <fcs_function name="kss/td/pitching">
      <function><or><eq><property>kss/td/touched</property><value>0</value></eq>
        <lt><property>kss/td/since</property><value>6.0</value></lt></or></function>
      <output>kss/use/pitch</output>
    </fcs_function>
    <!-- the flare: pitch to reach a sink rate of 0.16 /s x height, at least 0.3 m/s -->
    <fcs_function name="kss/td/flare-theta">
      <function><ifthen><property>kss/td/flare</property>
        <sum><property>kss/ref/theta</property><max><min><product><value>0.08</value>
          <difference><product><value>-1.0</value><max><value>0.3</value><product>
            <value>0.16</value><property>kss/td/h</property></product></max></product>
            <property>kss/hdot</property></difference></product>
          <value>0.13962634015954636</value></min><value>0.0</value></max></sum>
        <property>kss/cmd/theta</property></ifthen></function>
      <output>kss/cmd/theta</output>
    </fcs_function>
    <fcs_function name="kss/td/hdot">
      <function><property>kss/ref/hdot</property></function>
      <output>kss/cmd/hdot</output>
    </fcs_function>
  </channel>

  <!-- the roll-out: idle, spoilers, brakes 0.6 from 2-4 s, derotation at 1 deg/s for 6 s -->
  <channel name="kss-rollout" execute="kss/td/touched">
    <fcs_function name="kss/td/idle">
      <function><value>0.0</value></function>
      <output>fcs/throttle-cmd-norm[0]</output>
      <output>fcs/throttle-cmd-norm[1]</output>
      <output>fcs/throttle-cmd-norm[2]</output>
      <output>fcs/throttle-cmd-norm[3]</output>
    </fcs_function>
    <fcs_function name="kss/td/brake">
      <function><product><value>0.6</value><max><min><quotient><difference>
        <property>kss/td/since</property><value>2.0</value></difference><value>2.0</value>
      </quotient><value>1.0</value></min><value>0.0</value></max></product></function>
      <output>fcs/left-brake-cmd-norm</output>
      <output>fcs/right-brake-cmd-norm</output>
    </fcs_function>
    <fcs_function name="kss/td/spoilers">
      <function><value>1.0</value></function>
      <output>fcs/speedbrake-cmd-norm</output>
    </fcs_function>
    <fcs_function name="kss/td/derotate">
      <function><max><value>-0.03490658503988659</value><difference>
        <property>kss/td/theta-touch</property><product><property>kss/td/since</property>
        <value>0.017453292519943295</value></product></difference></max></function>
      <output>kss/cmd/theta</output>
    </fcs_function>
    <fcs_function name="kss/td/elevator">
      <function><ifthen><ge><property>kss/td/since</property><value>6.0</value></ge>
        <value>0.0</value><property>fcs/elevator-cmd-norm</property></ifthen></function>
      <output>fcs/elevator-cmd-norm</output>
    </fcs_function>
  </channel>

  <!-- altitude: hdot_c = 0.1 /s x height error, limited to +-5 m/s -->
  <channel name="kss-altitude" execute="kss/use/altitude">
    <fcs_function name="kss/altitude/hdot">
      <function><max><min><product><value>0.1</value><difference>
        <property>kss/ref/h</property><property>kss/h</property></difference></product>
        <value>5.0</value></min><value>-5.0</value></max></function>
      <output>kss/cmd/hdot</output>
    </fcs_function>
  </channel>

  <!-- climb: theta_c = theta_trim + 0.02 e + 0.004 integral(e), e = hdot_c - hdot (m/s);
       the integral clamped to +-0.1/0.004 -->
  <channel name="kss-climb" execute="kss/use/climb">
    <fcs_function name="kss/climb/e">
      <function><difference><property>kss/cmd/hdot</property><property>kss/hdot</property>
      </difference></function>
    </fcs_function>
    <fcs_function name="kss/climb/i">
      <function><max><min><sum><property>kss/climb/i</property><product>
        <property>kss/climb/e</property><property>simulation/dt</property></product></sum>
        <value>25.0</value></min><value>-25.0</value></max></function>
    </fcs_function>
    <fcs_function name="kss/climb/theta">
      <function><sum><property>kss/ref/theta</property>
        <product><value>0.02</value><property>kss/climb/e</property></product>
        <product><value>0.004</value><property>kss/climb/i</property></product></sum>
      </function>
      <output>kss/cmd/theta</output>
    </fcs_function>
  </channel>

  <!-- pitch: elevator = -4 (theta_c - theta) + 4 q, added to the trim's pitch trim -->
  <channel name="kss-pitch" execute="kss/use/pitch">
    <fcs_function name="kss/pitch/elevator">
      <function><max><min><sum>
        <product><value>-4.0</value><difference><property>kss/cmd/theta</property>
          <property>attitude/theta-rad</property></difference></product>
        <product><value>4.0</value><property>velocities/q-rad_sec</property></product>
      </sum><value>1.0</value></min><value>-1.0</value></max></function>
      <output>fcs/elevator-cmd-norm</output>
    </fcs_function>
  </channel>

  <!-- bank: aileron = 3 e + 0.3 integral(e) - p, e = phi_c - phi; the integral runs within
       2 deg of the command and is clamped to +-0.2/0.3 -->
  <channel name="kss-bank" execute="kss/use/bank">
    <fcs_function name="kss/bank/e">
      <function><difference><property>kss/cmd/phi</property>
        <property>attitude/phi-rad</property></difference></function>
    </fcs_function>
    <fcs_function name="kss/bank/i">
      <function><max><min><sum><property>kss/bank/i</property><product>
        <property>kss/bank/e</property><property>simulation/dt</property>
        <lt><abs><property>kss/bank/e</property></abs><value>0.03490658503988659</value></lt>
      </product></sum><value>0.6666666666666666</value></min>
        <value>-0.6666666666666666</value></max></function>
    </fcs_function>
    <fcs_function name="kss/bank/aileron">
      <function><max><min><sum>
        <product><value>3.0</value><property>kss/bank/e</property></product>
        <product><value>0.3</value><property>kss/bank/i</property></product>
        <product><value>-1.0</value><property>velocities/p-rad_sec</property></product>
      </sum><value>1.0</value></min><value>-1.0</value></max></function>
      <output>fcs/aileron-cmd-norm</output>
    </fcs_function>
  </channel>

  <!-- coordinate: rudder = -(3 beta + integral(beta)), the integral clamped to +-0.3 -->
  <channel name="kss-coordinate" execute="kss/use/coordinate">
    <fcs_function name="kss/coordinate/i">
      <function><max><min><sum><property>kss/coordinate/i</property><product>
        <property>aero/beta-rad</property><property>simulation/dt</property></product></sum>
        <value>0.3</value></min><value>-0.3</value></max></function>
    </fcs_function>
    <fcs_function name="kss/coordinate/rudder">
      <function><max><min><product><value>-1.0</value><sum>
        <product><value>3.0</value><property>aero/beta-rad</property></product>
        <property>kss/coordinate/i</property></sum></product>
        <value>1.0</value></min><value>-1.0</value></max></function>
      <output>fcs/rudder-cmd-norm</output>
    </fcs_function>
  </channel>

  <!-- heading on the ground: rudder (and nose-wheel steering) = -4 (psi_c - psi) + 2 r,
       psi_c = 0 (the runway), the error wrapped to +-pi -->
  <channel name="kss-heading" execute="kss/use/heading">
    <fcs_function name="kss/heading/e">
      <function><difference><ifthen><gt><property>attitude/psi-rad</property>
        <value>3.141592653589793</value></gt><value>6.283185307179586</value>
        <value>0.0</value></ifthen><property>attitude/psi-rad</property></difference>
      </function>
    </fcs_function>
    <fcs_function name="kss/heading/rudder">
      <function><max><min><sum>
        <product><value>-4.0</value><property>kss/heading/e</property></product>
        <product><value>2.0</value><property>velocities/r-rad_sec</property></product>
      </sum><value>1.0</value></min><value>-1.0</value></max></function>
      <output>fcs/rudder-cmd-norm</output>
    </fcs_function>
  </channel>

  <!-- speed (autothrottle, turn and approach only): throttle = trim + 0.1 e + 0.02
       integral(e), e = v_c - v (m/s, calibrated), the integral clamped to +-0.4/0.02 -->
  <channel name="kss-speed" execute="kss/use/speed">
    <fcs_function name="kss/speed/e">
      <function><difference><property>kss/ref/v</property><property>kss/v</property>
      </difference></function>
    </fcs_function>
    <fcs_function name="kss/speed/i">
      <function><max><min><sum><property>kss/speed/i</property><product>
        <property>kss/speed/e</property><property>simulation/dt</property></product></sum>
        <value>20.0</value></min><value>-20.0</value></max></function>
    </fcs_function>
    <fcs_function name="kss/speed/throttle">
      <function><max><min><sum><property>kss/ref/throttle</property>
        <product><value>0.1</value><property>kss/speed/e</property></product>
        <product><value>0.02</value><property>kss/speed/i</property></product></sum>
        <value>1.0</value></min><value>0.0</value></max></function>
      <output>fcs/throttle-cmd-norm[0]</output>
      <output>fcs/throttle-cmd-norm[1]</output>
      <output>fcs/throttle-cmd-norm[2]</output>
      <output>fcs/throttle-cmd-norm[3]</output>
    </fcs_function>
  </channel>
</system>
