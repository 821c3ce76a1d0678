<!-- Mutant of trees/nav2/docking_application_example.xml: dockRobot wrapped in ForceSuccess (as the application is): a failed docking still ends the run in SUCCESS, off the dock. -->
<!-- Copied verbatim from ros-navigation/navigation2 (Apache-2.0), nav2_docking/opennav_docking_bt/behavior_trees/application_example.xml at commit a3a97043ee93d92fe8d70ec56d183933169beb1c. -->

<!--
  This Behavior Tree undocks the robot, performs some token application, then returns to the dock.
  Shown below is an example of how you could use dock & undock actions in your application.

  Shown in the comment below is an example of how you could dock based on battery status as a possible common adaption:
  <ReactiveFallback name="DockIfBatteryLow">
    <inverter>
      <IsBatteryLow min_battery="0.2"/>
    </inverter>
    <DockRobot dock_id="{my_dock}">
  </ReactiveFallback>
-->

<root main_tree_to_execute="MainTree">
  <BehaviorTree ID="MainTree">
    <Sequence name="ApplicationTaskWithDocking">
      <!-- Force application success so we always attempt docking -->
      <ForceSuccess>
        <Sequence>
          <!-- Undock the robot if currently on dock to start -->
          <ReactiveFallback name="UndockIfDocked">
            <inverter>
              <IsBatteryCharging/>
            </inverter>
            <UndockRobot dock_type="{dock_type}" error_code_id="{undock_robot_error_code}" error_msg="{undock_robot_error_msg}" />
          </ReactiveFallback>
          <!-- Token Application -->
          <NavigateToPose goal="{picking_location}" error_code_id="{nav_to_pose_error_code}" error_msg="{nav_to_pose_error_msg}"/>
          <Wait wait_duration="5"/>
          <NavigateToPose goal="{placing_location}" error_code_id="{nav_to_pose__error_code}" error_msg="{nav_to_pose_error_msg}"/>
          <Wait wait_duration="5" error_code_id="{wait_error_code}" error_msg="{wait_error_msg}"/>
        </Sequence>
      </ForceSuccess>
      <!-- Always dock back at charger at end -->
      <ForceSuccess><DockRobot dock_id="{dock_id}" error_code_id="{dock_robot_error_code}" error_msg="{dock_robot_error_msg}"/></ForceSuccess>
    </Sequence>
  </BehaviorTree>
</root>
