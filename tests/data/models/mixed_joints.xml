<!-- MuJoCo joint kinds and equalities together: a body with two hinges (a
     universal joint), a slide, a ball, a free body welded to a link, a hinge
     locked by a one-joint equality, and a defaults class with childclass. -->
<mujoco model="mixed_joints">
  <default>
    <default class="arm"><joint type="hinge" axis="0 0 1"/><geom type="sphere" size="0.05"/></default>
  </default>
  <worldbody>
    <body name="u" pos="0 0 1" childclass="arm">
      <joint name="u1" axis="1 0 0"/><joint name="u2" axis="0 1 0"/>
      <geom/>
      <body name="s" pos="0.5 0 0">
        <joint name="slide" type="slide" axis="1 0 0"/><geom/>
        <body name="ballb" pos="0.3 0.1 0"><joint name="ball" type="ball"/><geom/>
          <body name="tip" pos="0.2 0 0"><joint name="tipj"/><geom/></body>
        </body>
      </body>
    </body>
    <body name="loose" pos="1 0.1 1.2"><freejoint name="fly"/><geom type="box" size="0.1 0.1 0.1"/></body>
  </worldbody>
  <equality>
    <weld name="glue" body1="loose" body2="ballb"/>
    <joint name="hold_tip" joint1="tipj"/>
  </equality>
</mujoco>
