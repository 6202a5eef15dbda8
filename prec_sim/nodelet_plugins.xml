<library path="lib/libprec_sim_nodelets">
  <class name="prec_sim/SimNodelet" type="prec::sim::SimNodelet" base_class_type="nodelet::Nodelet">
    <description>The MuJoCo sim node (config/sim.yaml) as a nodelet: zero-copy observations and
      actions with a policy server in the same manager.</description>
  </class>
</library>
