<library path="lib/libprec_server_nodelets">
  <class name="prec_server/PolicyServerNodelet" type="prec::server::PolicyServerNodelet"
         base_class_type="nodelet::Nodelet">
    <description>The policy server (config/policy_server.yaml) as a nodelet: zero-copy
      observations and actions with the sim nodelet in the same manager.</description>
  </class>
</library>
